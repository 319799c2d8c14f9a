tubular_add_gtest(NAME TubularSSMTests
  SOURCES TubularSSMPipelineTest.cpp
  LIBRARIES TubularSSMLogic)
