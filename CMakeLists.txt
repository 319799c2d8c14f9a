cmake_minimum_required(VERSION 3.16)

# C is enabled because VTK/ITK configuration try-compiles C code.
project(TubularShape VERSION 0.1.0 LANGUAGES C CXX)

set(EXTENSION_HOMEPAGE "https://github.com/tubularshape/TubularShape")
set(EXTENSION_CATEGORY "Shape Analysis")
set(EXTENSION_CONTRIBUTORS "The TubularShape developers")
set(EXTENSION_DESCRIPTION "Cylindrical parameterization of tubular anatomy, virtual colon dissection, statistical shape models and fixation-plate design.")
set(EXTENSION_DEPENDS "NA")

option(TUBULAR_BUILD_TESTING "Build the unit and pipeline tests" ON)
option(TUBULAR_BUILD_BENCHMARKS "Build the benchmark executables" ON)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(BUILD_SHARED_LIBS ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(TUBULAR_CCACHE ccache)
if(TUBULAR_CCACHE)
  set(CMAKE_C_COMPILER_LAUNCHER ${TUBULAR_CCACHE})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${TUBULAR_CCACHE})
endif()

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/CMake)

# Where the build puts what a Slicer installation would load.
set(TUBULAR_CLI_MODULES_DIR ${CMAKE_BINARY_DIR}/lib/TubularShape/cli-modules)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

# Debian's Python has vtk and numpy; another python3 may come first on PATH.
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter for the tests")
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development)
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import vtkmodules.vtkCommonCore, numpy"
  RESULT_VARIABLE TUBULAR_PYTHON_CHECK OUTPUT_QUIET ERROR_QUIET)
if(NOT TUBULAR_PYTHON_CHECK EQUAL 0)
  message(FATAL_ERROR "${Python3_EXECUTABLE} cannot import vtk and numpy; use Debian's "
    "/usr/bin/python3 with python3-vtk9 and python3-numpy (-DPython3_EXECUTABLE=/usr/bin/python3)")
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(SuiteSparse REQUIRED)
find_package(OpenMesh REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# LBFGS++ (header-only, Debian's liblbfgspp-dev) minimizes the correspondence objectives.
find_path(LBFGSPP_INCLUDE_DIR LBFGS.h PATH_SUFFIXES include)
if(NOT LBFGSPP_INCLUDE_DIR OR NOT EXISTS ${LBFGSPP_INCLUDE_DIR}/LBFGSpp/LineSearchBacktracking.h)
  message(FATAL_ERROR "LBFGS++ was not found: install Debian's liblbfgspp-dev (scripts/install-dependencies.sh)")
endif()
# Checking for a display before rendering (Debian's VTK renders only through X and GLX).
find_package(X11 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(OpenGL REQUIRED COMPONENTS GLX)
# ITK reads images and does the voxel work of Segmentation/. Only the IO modules listed here are
# registered. ITK bundles its own Eigen: no translation unit may see both (see Segmentation/).
find_package(ITK 5.2 REQUIRED COMPONENTS
  ITKCommon ITKIOImageBase ITKIONRRD ITKIONIFTI ITKIOMeta ITKIOGDCM
  ITKThresholding ITKConnectedComponents ITKBinaryMathematicalMorphology ITKLabelMap
  ITKImageGrid ITKImageIntensity ITKMathematicalMorphology)

# GDCM (which ITK reads DICOM with) checks DICOM headers before ITK reads the pixels.
find_package(GDCM REQUIRED)

find_package(VTK 9.1 REQUIRED COMPONENTS
  CommonCore CommonDataModel CommonExecutionModel CommonMisc
  FiltersCore FiltersGeneral FiltersSources FiltersModeling
  IOLegacy IOXML IOXMLParser IOPLY IOImage IOCore
  ImagingCore ImagingColor
  RenderingCore RenderingOpenGL2 RenderingFreeType RenderingAnnotation InteractionStyle
  ChartsCore ViewsContext2D RenderingContext2D RenderingContextOpenGL2
  Python WrappingPythonCore
  GUISupportQt PythonInterpreter RenderingImage)

# The Workbench (host viewer): Qt 5 Widgets with VTK's QVTKOpenGLNativeWidget.
find_package(Qt5 5.15 REQUIRED COMPONENTS Widgets OpenGL Test)

if(TUBULAR_BUILD_TESTING)
  enable_testing()
endif()
include(TubularTesting)
include(TubularCLI)
include(TubularWorkbench)

# The algorithms, then the VTK modules (TubularCore and the module logics) and their Python
# wrapping, then everything that uses them.
add_subdirectory(Libs/TubularCore/Algorithms)
vtk_module_scan(
  MODULE_FILES
    ${CMAKE_CURRENT_SOURCE_DIR}/Libs/TubularCore/vtk.module
    ${CMAKE_CURRENT_SOURCE_DIR}/Modules/CylParam/Logic/vtk.module
    ${CMAKE_CURRENT_SOURCE_DIR}/Modules/VirtualDissection/Logic/vtk.module
    ${CMAKE_CURRENT_SOURCE_DIR}/Modules/TubularSSM/Logic/vtk.module
    ${CMAKE_CURRENT_SOURCE_DIR}/Modules/PlateDesign/Logic/vtk.module
    ${CMAKE_CURRENT_SOURCE_DIR}/Libs/Workbench/Bridge/vtk.module
  REQUEST_MODULES TubularShape::TubularCore TubularShape::CylParamLogic
    TubularShape::VirtualDissectionLogic TubularShape::TubularSSMLogic
    TubularShape::PlateDesignLogic TubularShape::WorkbenchBridge
  PROVIDES_MODULES TUBULAR_VTK_MODULES
  ENABLE_TESTS OFF)
vtk_module_build(MODULES ${TUBULAR_VTK_MODULES} INSTALL_HEADERS OFF PACKAGE TubularShape)
include(TubularPython)

if(TUBULAR_BUILD_TESTING)
  add_subdirectory(Libs/TubularCore/Testing)
endif()
add_subdirectory(Libs/Workbench)
add_subdirectory(Modules/CylParam)
add_subdirectory(Modules/VirtualDissection)
add_subdirectory(Modules/TubularSSM)
add_subdirectory(Modules/PlateDesign)
add_subdirectory(Applications/TubularSegment)
add_subdirectory(Applications/tubular)

if(TUBULAR_BUILD_TESTING)
  add_subdirectory(Testing)
endif()
