tubular_add_gtest(NAME CylParamTests
  SOURCES CylParamLogicTest.cpp CylParamCliTest.cpp
  LIBRARIES CylParamLogic)
target_compile_definitions(CylParamTests PRIVATE CYLPARAM_EXECUTABLE="$<TARGET_FILE:CylParam>")
add_dependencies(CylParamTests CylParam)
