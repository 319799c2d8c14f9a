#pragma once

// The quality of a shape model (§3.7.2, Eqs. 3.37-3.40): compactness, reconstruction,
// generalization and specificity for m = 1 .. M modes, each with its standard error. Distances
// are area-weighted mean closest-point distances in mm to the subjects' own surfaces, with the
// model fitted as errata E23 says (closest points, rigid Procrustes, projection, iterated), not
// landmark-to-landmark distances (which favour models optimized on those landmarks). The
// specificity's nearest subject is looked for among the ten nearest by landmark distance.

#include "Core/Progress.h"
#include "Mesh/TriangleMesh.h"

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <vector>

namespace tubular::stats
{

struct QualityInput
{
  /// Each subject's landmarks in the model frame, n_p x 3.
  std::vector<Eigen::Matrix<double, Eigen::Dynamic, 3>> landmarks;
  /// Each subject's own surface in the model frame.
  std::vector<TriangleMesh> surfaces;
  /// The landmark grid's triangles.
  Faces faces;
};

struct QualityRow
{
  int modes = 0;
  double compactness = 0.0, compactnessSe = 0.0;       // per landmark, mm^2 (errata E2)
  double compactnessFraction = 0.0;                    // of the total variance
  double reconstruction = 0.0, reconstructionSe = 0.0; // mm
  double generalization = 0.0, generalizationSe = 0.0; // mm
  double specificity = 0.0, specificitySe = 0.0;       // mm
};

struct QualitySettings
{
  int maxModes = 0;  // 0: the modes that hold 99 % of the variance
  int samples = 200; // n_t for specificity
  std::uint64_t seed = 1;
  int fitIterations = 100; // at most, for each fit (it stops when its error stops falling)
  int threads = 0;
  ProgressCallback progress;
  std::function<bool()> keepGoing; // return false to cancel (throws CancelledError)
};

/// The four measures for m = 1 .. M. Throws InvalidInputError for fewer than 3 subjects or
/// inconsistent input.
std::vector<QualityRow> modelQuality(const QualityInput& input, const QualitySettings& settings);

/// The area-weighted mean distance from the surface `from` to the surface `to` (mm).
double meanSurfaceDistance(const TriangleMesh& from, const TriangleMesh& to);

} // namespace tubular::stats
