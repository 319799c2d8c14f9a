#pragma once

// Shape differences between groups, landmark by landmark (§5.5.2): the unpaired Hotelling T²
// of Eq. 5.19 and the paired one of Eq. 5.24, their p-values by permutation of the group
// labels (errata E12: p = (1 + #{t_i >= t_ref}) / (m + 1), or exact enumeration when there are
// fewer labellings than permutations), and the Benjamini-Hochberg procedure of Eq. 5.26 with
// "no discovery" when i_FDR = 0 and BH-adjusted q-values (errata E13).
//
// The same labellings serve every landmark: the group sums of all landmarks for a block of
// labellings are one matrix product.

#include "Core/Progress.h"

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <vector>

namespace tubular::stats
{

/// One subject's landmarks, n_p x 3 (all subjects in correspondence).
using LandmarkSet = Eigen::Matrix<double, Eigen::Dynamic, 3>;

/// Eq. 5.19 at every landmark for the labelling `inX` (1: group X, 0: group Y). Needs
/// n_x, n_y >= 2 and n_x + n_y >= 5 (errata E19); throws InvalidInputError otherwise.
Eigen::VectorXd hotellingUnpaired(const std::vector<LandmarkSet>& subjects,
                                  const std::vector<char>& inX);

/// Eq. 5.24 at every landmark for the pair differences z_i = x_i - y_i, each taken with the
/// sign `signs[i]` (+1 or -1: a swap within the pair). Needs n >= 4 pairs.
Eigen::VectorXd hotellingPaired(const std::vector<LandmarkSet>& differences,
                                const std::vector<int>& signs);

struct PermutationSettings
{
  int permutations = 10000; // m; fewer distinct labellings are enumerated instead
  std::uint64_t seed = 1;
  int threads = 0; // 0: all cores
  ProgressCallback progress;
  std::function<bool()> keepGoing; // return false to cancel (throws CancelledError)
};

struct GroupTest
{
  Eigen::VectorXd statistic; // t_ref per landmark
  Eigen::VectorXd p;         // per landmark, never 0
  int labellings = 0;        // permutations used (or enumerated labellings)
  bool exact = false;        // every labelling enumerated
};

/// The unpaired test of the groups `inX` / not `inX`: permutations of the labels (n_x kept).
GroupTest unpairedTest(const std::vector<LandmarkSet>& subjects, const std::vector<char>& inX,
                       const PermutationSettings& settings);

/// The paired test of the pairs (x_i, y_i): swaps within pairs.
GroupTest pairedTest(const std::vector<LandmarkSet>& x, const std::vector<LandmarkSet>& y,
                     const PermutationSettings& settings);

/// Shape against a numeric covariate (age, weight, ...) landmark by landmark, as a linear
/// regression of each landmark's position on the covariate: the slope (mm per unit of the
/// covariate) and the fraction of the landmark's variance it explains, R^2 = |b|^2 S_xx / S_yy.
/// p by permutation of the covariate over the subjects, p = (1 + #{R^2_i >= R^2_ref}) / (m + 1).
struct CovariateTest
{
  Eigen::Matrix<double, Eigen::Dynamic, 3> slope; // per landmark, mm per unit
  Eigen::VectorXd rSquared;                       // per landmark, in [0, 1]
  Eigen::VectorXd p;                              // per landmark, never 0
  int permutations = 0;
};

/// Needs at least 5 subjects and a covariate that is not constant; throws InvalidInputError.
CovariateTest covariateTest(const std::vector<LandmarkSet>& subjects, const Eigen::VectorXd& x,
                            const PermutationSettings& settings);

struct FalseDiscoveryRate
{
  std::vector<char> significant; // per landmark, after BH at alpha
  Eigen::VectorXd q;             // BH-adjusted p-values (capped at 1)
  int discoveries = 0;
  double threshold = 0.0; // p_(i_FDR); 0 when there is no discovery
};

/// Benjamini-Hochberg at level alpha (Eq. 5.26 as errata E13 says).
FalseDiscoveryRate benjaminiHochberg(const Eigen::VectorXd& p, double alpha = 0.05);

/// The number of ways to choose k of n, or a value above `cap` when it exceeds it.
double binomial(int n, int k, double cap = 1e18);

} // namespace tubular::stats
