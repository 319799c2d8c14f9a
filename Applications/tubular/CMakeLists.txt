# tubular: the command-line front end for people at a shell.
add_executable(tubular tubular.cxx Demo.cxx)
target_link_libraries(tubular PRIVATE CylParamCommand VirtualDissectionCommand PolypCandidatesCommand ColonRegistrationCommand SegmentCommand
  TubularSSMCommand TubularSSMAnalysisCommand PlateDesignCommand)
target_compile_definitions(tubular PRIVATE TUBULAR_VERSION="${PROJECT_VERSION}")
