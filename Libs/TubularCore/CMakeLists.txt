# TubularCore: the shared library of the suite.
#
# Two zones with one border, enforced here: the algorithms (TubularAlgorithms) see only Eigen
# and SuiteSparse; the boundary zone (IO, Scene, Rendering, CLI) adds VTK. Everything is linked
# into one shared library, TubularCore.

set(TUBULAR_ALGORITHM_SOURCES
  Algorithms/Mesh/BoundaryEars.cpp
  Algorithms/Mesh/DescentLine.cpp
  Algorithms/Mesh/MeshCleaning.cpp
  Algorithms/Mesh/MeshConnectivity.cpp
  Algorithms/Mesh/MeshGeometry.cpp
  Algorithms/Mesh/MeshTopology.cpp
  Algorithms/Mesh/PathInsertion.cpp
  Algorithms/Mesh/ShortestPath.cpp
  Algorithms/Mesh/SurfaceOpening.cpp
  Algorithms/Mesh/TubeOrientation.cpp
  Algorithms/Mesh/TriangleTree.cpp
  Algorithms/Mesh/TubePreparation.cpp
  Algorithms/Parameterization/ConformalCylindrical.cpp
  Algorithms/Parameterization/ConstrainedLaplacianSolver.cpp
  Algorithms/Parameterization/CotangentLaplacian.cpp
  Algorithms/Parameterization/CylindricalMap.cpp
  Algorithms/Parameterization/Distortion.cpp
  Algorithms/Parameterization/HakerCylindrical.cpp
  Algorithms/Parameterization/ProgressiveMesh.cpp
  Algorithms/Parameterization/SeamPath.cpp
  Algorithms/Parameterization/StretchCylindrical.cpp
  Algorithms/Parameterization/TubeParameterization.cpp
  Algorithms/Phantoms/ColonPhantom.cpp
  Algorithms/Phantoms/DefectPhantoms.cpp
  Algorithms/Phantoms/SweptTube.cpp
  Algorithms/Phantoms/TubePhantoms.cpp
  Algorithms/Unfolding/Centreline.cpp
  Algorithms/Unfolding/FlatMesh.cpp
  Algorithms/Unfolding/FlatNavigation.cpp
  Algorithms/Unfolding/ShadingNormals.cpp
)

add_library(TubularAlgorithms OBJECT ${TUBULAR_ALGORITHM_SOURCES})
target_include_directories(TubularAlgorithms PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/Algorithms)
target_link_libraries(TubularAlgorithms PUBLIC Eigen3::Eigen SuiteSparse::CHOLMOD
  OpenMeshCore Boost::headers)
target_compile_options(TubularAlgorithms PRIVATE -Wall -Wextra)

set(TUBULAR_BOUNDARY_SOURCES
  CLI/CliModule.cxx
  CLI/CommandProgress.cxx
  IO/AtomicFile.cxx
  IO/MeshConversion.cxx
  IO/MeshIO.cxx
  IO/SimpleSurfaceFormats.cxx
  Rendering/DissectionRenderer.cxx
  Rendering/ParameterizationDisplay.cxx
  Rendering/RenderingSupport.cxx
  Rendering/SurfaceRenderer.cxx
  IO/MarkupsIO.cxx
  Scene/FlatModel.cxx
  Scene/ParameterizedModel.cxx
  Scene/vtkTubularMarkupsNode.cxx
  Scene/vtkTubularModelNode.cxx
  Scene/vtkTubularNode.cxx
  Scene/vtkTubularParameterNode.cxx
  Scene/vtkTubularScene.cxx
)

add_library(TubularCore SHARED $<TARGET_OBJECTS:TubularAlgorithms> ${TUBULAR_BOUNDARY_SOURCES})
target_include_directories(TubularCore PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/Algorithms
  ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(TubularCore PUBLIC Eigen3::Eigen SuiteSparse::CHOLMOD OpenMeshCore Boost::headers
  nlohmann_json::nlohmann_json
  VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel VTK::FiltersCore
  VTK::IOLegacy VTK::IOXML VTK::IOXMLParser VTK::IOPLY VTK::IOImage
  VTK::RenderingCore VTK::RenderingOpenGL2 VTK::RenderingFreeType VTK::RenderingAnnotation
  VTK::InteractionStyle)
target_compile_options(TubularCore PRIVATE -Wall)
vtk_module_autoinit(TARGETS TubularCore MODULES
  VTK::RenderingCore VTK::RenderingOpenGL2 VTK::RenderingFreeType VTK::InteractionStyle)

if(TUBULAR_BUILD_TESTING)
  add_subdirectory(Testing)
endif()
