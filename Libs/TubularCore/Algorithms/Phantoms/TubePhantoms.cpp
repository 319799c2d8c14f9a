#include "Phantoms/TubePhantoms.h"

#include "Core/Errors.h"
#include "Parameterization/CylindricalMap.h"
#include "Phantoms/SmoothCurve.h"
#include "Phantoms/SweptTube.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace tubular::phantoms
{

namespace
{

SweepSpec straightSweep(double length, int around, int along, bool staggered)
{
  SweepSpec spec;
  spec.around = around;
  spec.along = along;
  spec.staggered = staggered;
  spec.centre = [length](double s) { return Eigen::Vector3d(0.0, 0.0, s * length); };
  return spec;
}

} // namespace

TriangleMesh openCylinder(double radius, double length, int around, int along, bool staggered)
{
  SweepSpec spec = straightSweep(length, around, along, staggered);
  spec.radius = [radius](double, double) { return radius; };
  return sweepTube(spec);
}

TriangleMesh planarAnnulus(double inner, double outer, int around, int rings)
{
  if (!(inner > 0.0 && outer > inner) || around < 3 || rings < 2)
  {
    throw InvalidInputError("an annulus needs 0 < inner < outer, 3 vertices around, 2 rings");
  }
  TriangleMesh mesh;
  mesh.V.resize(static_cast<Eigen::Index>(around) * rings, 3);
  const double step = kTwoPi / around;
  for (int j = 0; j < rings; ++j)
  {
    const double r = inner * std::pow(outer / inner, static_cast<double>(j) / (rings - 1));
    for (int i = 0; i < around; ++i)
    {
      const double theta = step * (i + 0.5 * j);
      mesh.V.row(j * around + i) << r * std::cos(theta), r * std::sin(theta), 0.0;
    }
  }
  mesh.F.resize(static_cast<Eigen::Index>(2) * around * (rings - 1), 3);
  int f = 0;
  for (int j = 0; j + 1 < rings; ++j)
  {
    for (int i = 0; i < around; ++i)
    {
      const int a = j * around + i, b = j * around + (i + 1) % around;
      const int c = (j + 1) * around + (i + 1) % around, d = (j + 1) * around + i;
      mesh.F.row(f++) << a, b, d;
      mesh.F.row(f++) << b, c, d;
    }
  }
  return mesh;
}

TriangleMesh coneFrustum(double r0, double r1, double length, int around, int along)
{
  SweepSpec spec = straightSweep(length, around, along, true);
  spec.radius = [r0, r1](double, double s) { return r0 + (r1 - r0) * s; };
  return sweepTube(spec);
}

TriangleMesh swollenTube(double r0, double rMax, double length, int around, int along)
{
  SweepSpec spec = straightSweep(length, around, along, true);
  spec.radius = [r0, rMax](double, double s)
  {
    const double bump = std::sin(M_PI * s);
    return r0 + (rMax - r0) * bump * bump;
  };
  return sweepTube(spec);
}

TriangleMesh curvedVessel(double radius, double length, int around, int along)
{
  SweepSpec spec;
  spec.around = around;
  spec.along = along;
  const double bend = 2.0 * M_PI / 3.0;
  const double arcRadius = length / bend;
  spec.centre = [arcRadius, bend, length](double s)
  {
    const double a = bend * s;
    // An arc in the x-z plane that also climbs in y: a gentle helix.
    return Eigen::Vector3d(arcRadius * (1.0 - std::cos(a)), 0.15 * length * s * s,
                           arcRadius * std::sin(a));
  };
  spec.radius = [radius](double theta, double s)
  {
    const double profile =
        radius * (1.0 - 0.3 * s + 0.15 * std::exp(-std::pow((s - 0.45) / 0.12, 2)));
    const double turn = theta - M_PI * s; // the ellipse turns by half a turn along the vessel
    const double a = 1.3, b = 1.0 / 1.3;  // semi-axes ratio 1.3 * 1.3 around a unit mean
    const double ellipse =
        1.0 / std::sqrt(std::pow(std::cos(turn) / a, 2) + std::pow(std::sin(turn) / b, 2));
    return profile * ellipse;
  };
  return sweepTube(spec);
}

TriangleMesh boneLikeSurface(double length, int vertexCount)
{
  const double radius = 0.07 * length;
  const double circumference = kTwoPi * radius;
  const int around =
      std::max(12, static_cast<int>(std::round(std::sqrt(vertexCount * circumference / length))));
  const int along = std::max(8, vertexCount / around + 2);
  const std::vector<Eigen::Vector3d> control = {{0, 0, -0.5 * length},
                                                {0.08 * length, 0.02 * length, -0.2 * length},
                                                {-0.02 * length, 0.0, 0.1 * length},
                                                {-0.1 * length, -0.05 * length, 0.5 * length}};
  const SmoothCurve curve(control);
  SweepSpec spec;
  spec.around = around;
  spec.along = along;
  spec.closed = true;
  spec.centre = [curve](double s) { return curve(s); };
  spec.radius = [radius](double theta, double s)
  {
    const double ends = 1.0 + 0.7 * std::exp(-std::pow((s - 0.1) / 0.09, 2)) +
                        0.5 * std::exp(-std::pow((s - 0.9) / 0.09, 2));
    const double cap = std::sqrt(std::max(0.0, std::sin(M_PI * s)));
    const double flattening =
        1.0 / std::sqrt(std::pow(std::cos(theta) / 1.25, 2) + std::pow(std::sin(theta) * 1.25, 2));
    return radius * ends * cap * flattening;
  };
  return sweepTube(spec);
}

} // namespace tubular::phantoms
