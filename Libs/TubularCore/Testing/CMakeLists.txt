tubular_add_gtest(NAME TubularAlgorithmsTests
  SOURCES
    MeshTopologyTest.cpp
    TubePreparationTest.cpp
    ConformalCylindricalTest.cpp
    HakerCylindricalTest.cpp
    DistortionTest.cpp
    PathInsertionTest.cpp
    PhantomsTest.cpp
    StretchCylindricalTest.cpp
    UnfoldingTest.cpp
  LIBRARIES TubularCore VTK::IOImage)

tubular_add_gtest(NAME TubularBoundaryTests
  SOURCES
    MeshIOTest.cpp
    BoundaryZoneTest.cpp
    SceneStorageTest.cpp
  LIBRARIES TubularCore VTK::IOImage)
