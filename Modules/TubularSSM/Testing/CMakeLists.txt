tubular_add_gtest(NAME TubularSSMTests
  SOURCES TubularSSMPipelineTest.cpp TubularSSMCliTest.cpp TubularSSMAnalysisTest.cpp
  LIBRARIES TubularSSMLogic)
target_compile_definitions(TubularSSMTests PRIVATE TUBULARSSM_EXECUTABLE="$<TARGET_FILE:TubularSSM>"
  TUBULAR_EXECUTABLE="$<TARGET_FILE:tubular>")
add_dependencies(TubularSSMTests TubularSSM tubular)

tubular_add_gtest(NAME TubularSSMRealDataTests SOURCES TubularSSMRealDataTest.cpp
  LIBRARIES TubularSSMLogic LABELS realdata)
