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
    PolypDetectionTest.cpp
    ColonRegistrationTest.cpp
  LIBRARIES TubularCore VTK::IOImage nlohmann_json::nlohmann_json)

tubular_add_gtest(NAME TubularShapeAlgorithmsTests
  SOURCES
    SplineTest.cpp
    ShapeModelTest.cpp
    CorrespondenceObjectiveTest.cpp
    CorrespondenceQualityTest.cpp
    CorrespondenceOrientationTest.cpp
    CorrespondenceStagesTest.cpp
    PlatesTest.cpp
    GroupTestsTest.cpp
    ModelQualityTest.cpp
  LIBRARIES TubularCore)

tubular_add_gtest(NAME TubularBoundaryTests
  SOURCES
    MeshIOTest.cpp
    BoundaryZoneTest.cpp
    FigureTest.cpp
    SceneStorageTest.cpp
    MarkupsSchemaTest.cpp
    SurfaceReadersTest.cpp
  LIBRARIES TubularCore VTK::IOImage VTK::IOLegacy VTK::IOXML VTK::IOPLY VTK::FiltersSources
    nlohmann_json::nlohmann_json)

tubular_add_gtest(NAME TubularSegmentationTests
  SOURCES
    SegmentationTest.cpp
    SurfaceRepairTest.cpp
    DicomSeriesTest.cpp
    ImageFilesTest.cpp
  LIBRARIES TubularCore ${ITK_LIBRARIES} ZLIB::ZLIB)
