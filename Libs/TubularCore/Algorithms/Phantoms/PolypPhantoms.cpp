#include "Phantoms/PolypPhantoms.h"

#include "Core/Errors.h"
#include "Core/Random.h"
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

// Height of a spherical cap of base radius a and height h at distance r from its axis.
double capHeight(double a, double h, double r)
{
  if (r >= a)
  {
    return 0.0;
  }
  const double sphere = (a * a + h * h) / (2.0 * h);
  return std::sqrt(sphere * sphere - r * r) - (sphere - h);
}

} // namespace

ColonMaterial colonMaterial(const DetectionColonSpec& spec)
{
  if (spec.vertexCount < 1000 || !(spec.length > 0.0) || !(spec.radius > 0.0) || spec.polyps < 0 ||
      !(spec.minimumSize > 0.0) || spec.maximumSize < spec.minimumSize)
  {
    throw InvalidInputError("a detection phantom needs at least 1000 vertices, a positive size "
                            "and polyp sizes from a positive minimum up to the maximum");
  }
  const double R = spec.radius, L = spec.length;
  Random random(spec.seed);
  ColonMaterial material;
  material.spec = spec;
  material.teniaAngle = random.uniform(0.0, kTwoPi / 3.0);
  const double sector = kTwoPi / 3.0;
  // Folds: each third its own irregular row, none within 20 mm of the ends.
  material.folds.resize(3);
  for (int j = 0; j < 3; ++j)
  {
    double s = (20.0 + random.uniform(0.0, spec.foldSpacing)) / L;
    while (s < 1.0 - 20.0 / L)
    {
      material.folds[j].push_back(s);
      s += spec.foldSpacing * random.uniform(0.65, 1.35) / L;
    }
  }
  // Polyps: spread along the colon away from the ends; some next to a fold.
  for (int k = 0; k < spec.polyps; ++k)
  {
    SessilePolyp polyp;
    polyp.size = random.uniform(spec.minimumSize, spec.maximumSize);
    polyp.height = 0.5 * polyp.size * random.uniform(0.45, 0.8);
    // Not on a tenia: between a quarter and three quarters of a third.
    const int j = static_cast<int>(random.uniform(0.0, 3.0)) % 3;
    const double within = random.uniform(0.25, 0.75);
    polyp.angle = std::fmod(material.teniaAngle + (j + within) * sector, kTwoPi);
    const double s = 0.07 + 0.86 * (k + random.uniform(0.2, 0.8)) / std::max(1, spec.polyps);
    // Between two folds of its third near s: next to one (its base 1 to 2 mm from the fold's
    // foot, two half widths from its crest), or midway; either way at least 1 mm clear of the
    // other fold's foot, in the nearest gap wide enough (a polyp wedged between two folds that
    // overlap it is another lesion).
    const std::vector<double>& row = material.folds[j];
    polyp.nextToFold = random.uniform() < spec.nextToFoldShare;
    const double clear = (2.0 * spec.foldHalfWidth + 0.5 * polyp.size + 1.0) / L;
    const double offset =
        (2.0 * spec.foldHalfWidth + 0.5 * polyp.size + random.uniform(1.0, 2.0)) / L;
    std::vector<std::pair<double, double>> gaps;
    for (size_t g = 0; g + 1 < row.size(); ++g)
    {
      gaps.emplace_back(row[g], row[g + 1]);
    }
    std::sort(gaps.begin(), gaps.end(),
              [s](const auto& x, const auto& y) {
                return std::abs(0.5 * (x.first + x.second) - s) <
                       std::abs(0.5 * (y.first + y.second) - s);
              });
    polyp.position = -1.0;
    for (const auto& [before, after] : gaps)
    {
      const double at = polyp.nextToFold
                            ? ((s - before < after - s) ? before + offset : after - offset)
                            : 0.5 * (before + after);
      // Nor on another polyp: bases at least 3 mm apart (two polyps in one gap of one third
      // would otherwise stack into one odd lesion).
      const bool apart =
          std::all_of(material.polyps.begin(), material.polyps.end(),
                      [&](const SessilePolyp& other)
                      {
                        return std::hypot((at - other.position) * L,
                                          angleDifference(polyp.angle, other.angle) * R) >=
                               0.5 * (polyp.size + other.size) + 3.0;
                      });
      if (apart && at - before >= std::min(offset, clear) - 1e-12 &&
          after - at >= std::min(offset, clear) - 1e-12 && at > 30.0 / L && at < 1.0 - 30.0 / L)
      {
        polyp.position = at;
        break;
      }
    }
    if (polyp.position < 0.0)
    {
      throw InvalidInputError("the detection phantom's folds leave no room for a polyp of " +
                              std::to_string(polyp.size) + " mm: fewer polyps or wider folds");
    }
    material.polyps.push_back(polyp);
  }
  return material;
}

int ColonMaterial::sector(double theta, double& within) const
{
  const double third = kTwoPi / 3.0;
  const double from = wrapAngle(theta - teniaAngle);
  const int j = std::clamp(static_cast<int>(from / third), 0, 2);
  within = from / third - j;
  return j;
}

double ColonMaterial::inward(double theta, double s,
                             const std::function<double(size_t)>& polypDistance) const
{
  const double R = spec.radius, L = spec.length;
  double within = 0.0;
  const int j = sector(theta, within);
  double fold = 0.0;
  const double across = std::pow(std::sin(M_PI * within), 0.8); // crescent: none at the teniae
  for (double f : folds[j])
  {
    const double d = (s - f) * L / spec.foldHalfWidth;
    if (std::abs(d) < 6.0)
    {
      fold = std::max(fold, spec.foldHeight * across * std::exp(-d * d));
    }
  }
  double inward = fold;
  for (int t = 0; t < 3; ++t)
  {
    const double d =
        angleDifference(theta, teniaAngle + t * kTwoPi / 3.0) * R / spec.teniaHalfWidth;
    inward += spec.teniaHeight * std::exp(-d * d);
  }
  for (size_t k = 0; k < polyps.size(); ++k)
  {
    const SessilePolyp& polyp = polyps[k];
    // Beyond two sizes along the centreline no bend brings the wall back within its base.
    if (std::abs(s - polyp.position) * L > 2.0 * polyp.size + 5.0)
    {
      continue;
    }
    inward += capHeight(0.5 * polyp.size, polyp.height, polypDistance(k));
  }
  return inward;
}

DetectionColonPhantom detectionColonPhantom(const DetectionColonSpec& spec)
{
  const ColonMaterial material = colonMaterial(spec);
  const double R = spec.radius, L = spec.length;
  const SmoothCurve curve = colonCentreline(L);
  DetectionColonPhantom phantom;
  phantom.teniaAngle = material.teniaAngle;
  phantom.polyps = material.polyps;
  for (int j = 0; j < 3; ++j)
  {
    for (double f : material.folds[j])
    {
      phantom.folds.emplace_back(f, j);
    }
  }
  SweepSpec sweep;
  const double circumference = kTwoPi * R;
  sweep.around =
      std::max(12, static_cast<int>(std::round(std::sqrt(spec.vertexCount * circumference / L))));
  sweep.along = std::max(8, (spec.vertexCount + sweep.around - 1) / sweep.around);
  sweep.centre = [&curve](double s) { return curve(s); };
  // A polyp's footprint is a disc on the wall itself: distances are taken between points of the
  // plain wall (radius R), not along the centreline, which the wall inside a bend is shorter
  // than (a round polyp there would be squeezed into a ridge).
  const std::vector<SweepFrame> plainFrames = sweepFrames(sweep);
  const auto plainWall = [&](double theta, double s)
  { return Eigen::Vector3d(curve(s) + R * sweepDirection(plainFrames, theta, s)); };
  std::vector<Eigen::Vector3d> bases;
  for (const SessilePolyp& polyp : phantom.polyps)
  {
    bases.push_back(plainWall(polyp.angle, polyp.position));
  }
  sweep.radius = [&](double theta, double s)
  {
    return R - material.inward(theta, s,
                               [&](size_t k) { return (plainWall(theta, s) - bases[k]).norm(); });
  };
  phantom.mesh = sweepTube(sweep);
  const std::vector<SweepFrame> frames = sweepFrames(sweep);
  for (SessilePolyp& polyp : phantom.polyps)
  {
    polyp.top = sweepPoint(sweep, frames, polyp.angle, polyp.position);
  }
  return phantom;
}

} // namespace tubular::phantoms
