# TubularCore: the shared library of the suite, a VTK module so that its scene classes are
# wrapped for Python.
#
# Two zones with one border: the algorithms (Algorithms/, the object library TubularAlgorithms)
# see only Eigen, CHOLMOD, OpenMesh and Boost; the boundary zone (IO, Scene, Rendering, CLI)
# adds VTK, and ITK in the translation units that read images and segment them (never together
# with Eigen, which ITK bundles in its own copy). Both are linked into the one library TubularCore.

set(TUBULAR_WRAPPED_HEADERS
  Scene/vtkTubularLabelMapNode.h
  Scene/vtkTubularMarkupsNode.h
  Scene/vtkTubularModelNode.h
  Scene/vtkTubularNode.h
  Scene/vtkTubularParameterNode.h
  Scene/vtkTubularPlateSetNode.h
  Scene/vtkTubularScene.h
  Scene/vtkTubularShapeModelNode.h
  Scene/vtkTubularTableNode.h
  Scene/vtkTubularVolumeNode.h
  Segmentation/vtkTubularSegmentationLogic.h
)

set(TUBULAR_BOUNDARY_SOURCES
  CLI/CliCommand.cxx
  CLI/CliModule.cxx
  CLI/CommandProgress.cxx
  IO/AtomicFile.cxx
  IO/ByteCursor.cxx
  IO/Digest.cxx
  IO/FileProblem.cxx
  IO/ImageConversion.cxx
  IO/ImageFileCheck.cxx
  IO/ImageIO.cxx
  IO/LegacyVtkFormat.cxx
  IO/MarkupsIO.cxx
  IO/MeshConversion.cxx
  IO/MeshIO.cxx
  IO/NrrdIO.cxx
  IO/PhantomFiles.cxx
  IO/PlyFormat.cxx
  IO/OutputFolder.cxx
  IO/ShapeModelFolder.cxx
  IO/SimpleSurfaceFormats.cxx
  IO/TableIO.cxx
  IO/XmlPolyDataCheck.cxx
  Segmentation/MaskFilters.cxx
  Segmentation/SegmentationPipeline.cxx
  Segmentation/SurfaceExtraction.cxx
  Segmentation/SurfaceRepair.cxx
  Segmentation/VoxelMask.cxx
  Segmentation/vtkTubularSegmentationLogic.cxx
  Rendering/ChartRenderer.cxx
  Rendering/DisplayCheck.cxx
  Rendering/DissectionRenderer.cxx
  Rendering/IsolatedDrawing.cxx
  Rendering/ParameterizationDisplay.cxx
  Rendering/RenderingSupport.cxx
  Rendering/SliceRenderer.cxx
  Rendering/SurfaceRenderer.cxx
  Scene/FlatModel.cxx
  Scene/ParameterValues.cxx
  Scene/ParameterizedModel.cxx
  Scene/SceneStorage.cxx
  Scene/vtkTubularLabelMapNode.cxx
  Scene/vtkTubularMarkupsNode.cxx
  Scene/vtkTubularModelNode.cxx
  Scene/vtkTubularNode.cxx
  Scene/vtkTubularParameterNode.cxx
  Scene/vtkTubularPlateSetNode.cxx
  Scene/vtkTubularScene.cxx
  Scene/vtkTubularShapeModelNode.cxx
  Scene/vtkTubularTableNode.cxx
  Scene/vtkTubularVolumeNode.cxx
)

vtk_module_add_module(TubularShape::TubularCore
  SOURCES ${TUBULAR_BOUNDARY_SOURCES} $<TARGET_OBJECTS:TubularAlgorithms>
  HEADERS ${TUBULAR_WRAPPED_HEADERS})
vtk_module_include(TubularShape::TubularCore PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/Algorithms
  # The Python wrapper finds superclass headers by their bare names.
  ${CMAKE_CURRENT_SOURCE_DIR}/Scene ${CMAKE_CURRENT_SOURCE_DIR}/Segmentation)
vtk_module_link(TubularShape::TubularCore PUBLIC
  Eigen3::Eigen SuiteSparse::CHOLMOD OpenMeshCore OpenMeshTools Boost::headers nlohmann_json::nlohmann_json)
# ITK stays private: no public header of TubularCore includes it.
vtk_module_link(TubularShape::TubularCore PRIVATE ${ITK_LIBRARIES} gdcmMSFF ZLIB::ZLIB X11::X11 OpenGL::GLX)
target_compile_options(TubularCore PRIVATE -Wall)
vtk_module_autoinit(TARGETS TubularCore MODULES
  VTK::RenderingCore VTK::RenderingOpenGL2 VTK::RenderingFreeType VTK::InteractionStyle
  VTK::ChartsCore VTK::ViewsContext2D VTK::RenderingContext2D VTK::RenderingContextOpenGL2)
