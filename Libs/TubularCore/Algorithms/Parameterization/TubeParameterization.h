#pragma once

#include "Core/Progress.h"
#include "Mesh/TriangleMesh.h"
#include "Mesh/TubePreparation.h"
#include "Parameterization/ConformalCylindrical.h"
#include "Parameterization/CylindricalMap.h"
#include "Parameterization/Distortion.h"
#include "Parameterization/StretchCylindrical.h"

#include <string>
#include <vector>

namespace tubular
{

enum class ParameterizationMethod
{
  Conformal, // §2.4, well-posed form
  Haker,     // reference method of §2.6
  Stretch,   // §2.5, progressive stretch minimization
};

/// "conformal", "haker", "stretch".
std::string methodName(ParameterizationMethod method);
/// Inverse of methodName(); throws InvalidInputError listing the valid names.
ParameterizationMethod methodFromName(const std::string& name);
/// Every method name, in the order of the enum.
std::vector<std::string> methodNames();

struct TubeParameterizationOptions
{
  ParameterizationMethod method = ParameterizationMethod::Stretch;
  TubePreparationOptions preparation;
  /// Landmarks (conformal method only); vertex ids refer to the input mesh.
  std::vector<ParameterPin> pins;
  /// First seam vertex as an input vertex id (conformal method only; -1: automatic).
  int seamStartVertex = -1;
  /// Settings of the stretch method (its progress callback is ignored; use `progress`).
  StretchOptions stretch;
  /// A map that reverses triangles is not one-to-one: refused (SolverError) unless allowed.
  bool allowFlippedTriangles = false;
  ProgressCallback progress;
};

struct TubeParameterization
{
  PreparedTube tube;
  CylindricalMap map;
  DistortionReport distortion;
  /// Stage times and counts of the stretch method (zero for the others).
  StretchStatistics stretchStatistics;
};

/// Prepares the tube (see prepareTube), maps it with the chosen method and measures the
/// distortion. Throws the errors of the steps it runs, and SolverError when the map reverses
/// triangles (unless options.allowFlippedTriangles).
TubeParameterization parameterizeTube(const TriangleMesh& input,
                                      const TubeParameterizationOptions& options = {});

} // namespace tubular
