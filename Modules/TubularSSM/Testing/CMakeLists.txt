tubular_add_gtest(NAME TubularSSMTests
  SOURCES TubularSSMPipelineTest.cpp TubularSSMCliTest.cpp TubularSSMAnalysisTest.cpp
    TubularSSMCorrespondenceTest.cpp TubularSSMFoldersTest.cpp
  LIBRARIES TubularSSMLogic VTK::IOXML VTK::IOImage)
target_compile_definitions(TubularSSMTests PRIVATE TUBULARSSM_EXECUTABLE="$<TARGET_FILE:TubularSSM>"
  TUBULARSSMANALYSIS_EXECUTABLE="$<TARGET_FILE:TubularSSMAnalysis>"
  TUBULAR_EXECUTABLE="$<TARGET_FILE:tubular>")
add_dependencies(TubularSSMTests TubularSSM TubularSSMAnalysis tubular)

tubular_add_gtest(NAME TubularSSMRealDataTests SOURCES TubularSSMRealDataTest.cpp
  LIBRARIES TubularSSMLogic LABELS realdata TIMEOUT 1200)

tubular_add_gtest(NAME TubularSSMSlowTests SOURCES TubularSSMSlowTest.cpp
  LIBRARIES TubularSSMLogic LABELS slow TIMEOUT 1800)
target_compile_definitions(TubularSSMSlowTests PRIVATE TUBULAR_EXECUTABLE="$<TARGET_FILE:tubular>")
add_dependencies(TubularSSMSlowTests tubular)
