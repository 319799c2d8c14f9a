tubular_add_gtest(NAME PlateDesignTests SOURCES PlateDesignTest.cpp
  LIBRARIES PlateDesignLogic VTK::FiltersCore)
target_compile_definitions(PlateDesignTests PRIVATE
  PLATEDESIGN_EXECUTABLE="$<TARGET_FILE:PlateDesign>" TUBULAR_EXECUTABLE="$<TARGET_FILE:tubular>")
add_dependencies(PlateDesignTests PlateDesign tubular)
