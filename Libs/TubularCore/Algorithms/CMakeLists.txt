# The algorithms of TubularCore: Eigen, CHOLMOD, OpenMesh, Boost and LBFGS++ (header-only) only. No VTK, ITK or Qt:
# this target gets no include path to them (the design's dependency rule), and its objects are
# linked into the TubularCore library.

set(TUBULAR_ALGORITHM_SOURCES
  Detection/PolypDetection.cpp
  Mesh/BoundaryEars.cpp
  Mesh/Decimation.cpp
  Mesh/DescentLine.cpp
  Mesh/Handles.cpp
  Mesh/MeshCleaning.cpp
  Mesh/MeshConnectivity.cpp
  Mesh/MeshGeometry.cpp
  Mesh/MeshTopology.cpp
  Mesh/PathInsertion.cpp
  Mesh/ShortestPath.cpp
  Mesh/SurfaceOpening.cpp
  Mesh/TubeOrientation.cpp
  Mesh/TriangleTree.cpp
  Mesh/TubePreparation.cpp
  Mesh/Voxelization.cpp
  Parameterization/ConformalCylindrical.cpp
  Parameterization/ConstrainedLaplacianSolver.cpp
  Parameterization/CotangentLaplacian.cpp
  Parameterization/CylindricalMap.cpp
  Parameterization/Distortion.cpp
  Parameterization/HakerCylindrical.cpp
  Parameterization/ProgressiveMesh.cpp
  Parameterization/SeamPath.cpp
  Parameterization/StretchCylindrical.cpp
  Parameterization/TubeParameterization.cpp
  Plates/PlateClustering.cpp
  Plates/SolidPlate.cpp
  Registration/ColonRegistration.cpp
  Shape/Correspondence.cpp
  Shape/CorrespondenceObjective.cpp
  Shape/Minimizer.cpp
  Shape/ParameterLocator.cpp
  Shape/Procrustes.cpp
  Shape/ShapeModel.cpp
  Spline/CubicBSpline.cpp
  Statistics/GroupTests.cpp
  Statistics/ModelQuality.cpp
  Statistics/Outliers.cpp
  Spline/CylindricalSurface.cpp
  Spline/Reparameterization.cpp
  Phantoms/ColonPhantom.cpp
  Phantoms/CTPhantoms.cpp
  Phantoms/DefectPhantoms.cpp
  Phantoms/FeatureTubes.cpp
  Phantoms/PolypPhantoms.cpp
  Phantoms/RegistrationPhantoms.cpp
  Phantoms/SweptTube.cpp
  Phantoms/TubePhantoms.cpp
  Unfolding/Centreline.cpp
  Unfolding/FlatMesh.cpp
  Unfolding/FlatNavigation.cpp
  Unfolding/ShadingNormals.cpp
)

add_library(TubularAlgorithms OBJECT ${TUBULAR_ALGORITHM_SOURCES})
target_include_directories(TubularAlgorithms PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(TubularAlgorithms SYSTEM PRIVATE ${LBFGSPP_INCLUDE_DIR})
find_package(Threads REQUIRED)
target_link_libraries(TubularAlgorithms PUBLIC Eigen3::Eigen SuiteSparse::CHOLMOD
  OpenMeshCore OpenMeshTools Boost::headers Threads::Threads)
target_compile_options(TubularAlgorithms PRIVATE -Wall -Wextra)
