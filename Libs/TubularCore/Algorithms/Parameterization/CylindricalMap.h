#pragma once

#include "Mesh/TriangleMesh.h"

#include <string>

namespace tubular
{

/// A map of a tube onto the cylinder of unit radius and length h.
struct CylindricalMap
{
  /// #V by 2: column 0 the angle in [0, 2*pi), column 1 the axial coordinate in [0, h].
  ParameterCoordinates uv;
  /// Length h of the cylinder.
  double length = 0.0;
  /// Name of the method that made the map ("conformal", "haker", ...).
  std::string method;
};

constexpr double kTwoPi = 6.283185307179586476925286766559;

/// Wraps an angle into [0, 2*pi).
double wrapAngle(double angle);

/// The signed difference a - b of two angles, in [-pi, pi].
double angleDifference(double a, double b);

} // namespace tubular
