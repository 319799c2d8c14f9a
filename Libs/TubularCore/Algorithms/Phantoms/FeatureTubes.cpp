#include "Phantoms/FeatureTubes.h"

#include "Core/Errors.h"
#include "Core/Random.h"
#include "Phantoms/SweptTube.h"

#include <Eigen/Geometry>

#include <cmath>
#include <string>

namespace tubular::phantoms
{

namespace
{

Eigen::Matrix3d randomRotation(Random& random)
{
  // A uniformly distributed unit quaternion (four Gaussian components, normalized).
  Eigen::Quaterniond q(random.gaussian(), random.gaussian(), random.gaussian(), random.gaussian());
  return q.normalized().toRotationMatrix();
}

} // namespace

std::vector<FeatureTube> featureTubePopulation(const FeatureTubeSpec& spec)
{
  if (spec.count < 1 || spec.around < 8 || spec.along < 8 || !(spec.radius > 0.0) ||
      !(spec.minimumLength > 0.0) || spec.maximumLength < spec.minimumLength ||
      spec.swellingHeights.empty())
  {
    throw InvalidInputError("a feature tube population needs at least one subject, 8 x 8 "
                            "vertices, a positive radius and length range, and a swelling height");
  }
  Random random(spec.seed);
  std::vector<FeatureTube> out(spec.count);
  for (int i = 0; i < spec.count; ++i)
  {
    FeatureTube& tube = out[i];
    tube.group = i % static_cast<int>(spec.swellingHeights.size());
    tube.length = random.uniform(spec.minimumLength, spec.maximumLength);
    // The features' places in mm do not scale with the tube's length.
    const double meanLength = 0.5 * (spec.minimumLength + spec.maximumLength);
    tube.bumpAt = random.uniform(spec.minimumBumpAt, spec.maximumBumpAt) * meanLength / tube.length;
    tube.swellingAt =
        random.uniform(spec.minimumSwellingAt, spec.maximumSwellingAt) * meanLength / tube.length;
    const double L = tube.length, r0 = spec.radius;
    const double swelling = spec.swellingHeights[tube.group];
    const double bendRadius = L / spec.bend;
    SweepSpec sweep;
    sweep.around = spec.around;
    sweep.along = spec.along;
    // A circular arc symmetric about its middle: c(1 - s) is c(s) reflected.
    sweep.centre = [&](double s)
    {
      const double a = (s - 0.5) * spec.bend;
      return Eigen::Vector3d(bendRadius * (1.0 - std::cos(a)), 0.0, bendRadius * std::sin(a));
    };
    // The rotation-minimizing frame of a planar curve keeps its normal in the plane (or across
    // it): angle 0 is measured from the frame's normal at the first ring.
    const double bumpAngle = spec.bumpAngle;
    const double at = tube.swellingAt, bumpAt = tube.bumpAt;
    sweep.radius = [&, r0, L, swelling, at, bumpAt](double theta, double s)
    {
      const double around = r0 * std::remainder(theta - bumpAngle, 2.0 * M_PI);
      const double along = L * (s - bumpAt);
      const double bump = spec.bumpHeight * std::exp(-(around * around + along * along) /
                                                     (2.0 * spec.bumpWidth * spec.bumpWidth));
      const double z = L * (s - at) / spec.swellingWidth;
      return r0 + bump + swelling * std::exp(-0.5 * z * z);
    };
    tube.mesh = sweepTube(sweep);
    const std::vector<SweepFrame> frames = sweepFrames(sweep);
    tube.bumpTop = sweepPoint(sweep, frames, bumpAngle, tube.bumpAt);
    tube.swellingCrest = sweepPoint(sweep, frames, bumpAngle + M_PI, tube.swellingAt);
    // The pose: random, then turned over (a half turn about x) when needed so that the bump's
    // end is the lower end for even subjects and the upper one for odd subjects.
    Eigen::Matrix3d R = randomRotation(random);
    const Eigen::Vector3d t(random.uniform(-spec.maximumTranslation, spec.maximumTranslation),
                            random.uniform(-spec.maximumTranslation, spec.maximumTranslation),
                            random.uniform(-spec.maximumTranslation, spec.maximumTranslation));
    const Eigen::Vector3d bumpEnd = sweep.centre(0.0), otherEnd = sweep.centre(1.0);
    tube.bumpEndUp = i % 2 == 1;
    if (((R * bumpEnd).z() > (R * otherEnd).z()) != tube.bumpEndUp)
    {
      R = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix() * R;
    }
    tube.mesh.V = (tube.mesh.V * R.transpose()).rowwise() + t.transpose();
    tube.bumpTop = R * tube.bumpTop + t;
    tube.swellingCrest = R * tube.swellingCrest + t;
  }
  return out;
}

} // namespace tubular::phantoms
