#pragma once

// Populations of open tubes whose correspondence is known, for testing and benchmarking the
// shape model: every tube carries a small bump near one end at a fixed angle around it, and a
// swelling further along; the places of both along the tube are drawn independently of the
// tube's length (so that no parameterization by arc length brings them together). The tubes bend in
// a plane symmetric about their middle and are round, so only the bump tells one end from the other
// and fixes the angle. Each is placed in a random pose, with the end that the preparation's rule
// takes as first (the lower one) the bump's end for half of them and the other end for the rest.

#include "Mesh/TriangleMesh.h"

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace tubular::phantoms
{

struct FeatureTubeSpec
{
  int count = 16;
  int around = 48;                                     // vertices per ring
  int along = 121;                                     // rings
  double radius = 8.0;                                 // mm
  double minimumLength = 112.0, maximumLength = 128.0; // mm, along the centreline
  double bend = 0.6;                                   // rad: the arc the centreline turns through
  /// The bump's centre, drawn uniformly from this range of fractions of the mean length.
  double minimumBumpAt = 0.18, maximumBumpAt = 0.22;
  double bumpAngle = 1.0;  // rad, from the bend's inner side
  double bumpHeight = 3.5; // mm
  double bumpWidth = 5.0;  // mm, Gaussian sigma along the wall
  /// The swelling's centre, drawn likewise.
  double minimumSwellingAt = 0.5, maximumSwellingAt = 0.56;
  /// Swelling heights (mm) of the groups; subject i is in group i % size.
  std::vector<double> swellingHeights{4.0};
  double swellingWidth = 7.0;       // mm, Gaussian sigma along the tube
  double maximumTranslation = 30.0; // mm
  std::uint64_t seed = 21;
};

struct FeatureTube
{
  TriangleMesh mesh; // in its pose, RAS mm, outward faces
  /// The features in the same coordinates: the bump's top, and the swelling's crest on the
  /// side opposite the bump.
  Eigen::Vector3d bumpTop, swellingCrest;
  double length = 0.0;     // mm
  double bumpAt = 0.0;     // fraction of the length from the bump's end
  double swellingAt = 0.0; // likewise
  int group = 0;
  /// The bump's end is the upper one (superior): the preparation's rule then starts at the
  /// other end.
  bool bumpEndUp = false;
};

/// The population of `spec`, deterministic for its seed.
std::vector<FeatureTube> featureTubePopulation(const FeatureTubeSpec& spec = {});

} // namespace tubular::phantoms
