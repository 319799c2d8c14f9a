#pragma once

// Plate templates for a population (§5.5.3, §5.6.3): the region of contact (ROC) of every
// subject, aligned rigidly (no scaling: plates come in sizes), clustered by k-means, and the
// fitting errors E50, E90, E100 of errata E14 (unsquared distances after a rigid alignment to
// the subject's plate; the k-th smallest with k = ceil(q n_v / 100)).

#include "Core/Progress.h"
#include "Shape/Procrustes.h"

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <vector>

namespace tubular::plates
{

/// The landmarks of one ROC, n_v x 3, in a fixed landmark order.
using Patch = Eigen::Matrix<double, Eigen::Dynamic, 3>;

using shape::procrustes;
using shape::RigidMotion;

/// Generalized Procrustes without scaling: every patch aligned to the mean of the others' until
/// the mean stops moving, then all moved together so that their mean lies on `frame` (the ROC on
/// the mean surface) as well as a rigid motion allows. Each patch keeps its size exactly.
std::vector<Patch> alignPatches(const std::vector<Patch>& patches, const Patch& frame,
                                int maxIterations = 100, double tolerance = 1e-12);

/// The k-th smallest of `distances` with k = ceil(q n / 100), q in (0, 100] (errata E14).
double quantileDistance(std::vector<double> distances, double q);

/// The fit of one subject's aligned ROC to a plate: the ROC moved rigidly onto the plate, then
/// its distance to the plate at every landmark (mm).
std::vector<double> fitDistances(const Patch& roc, const Patch& plate);

struct SubjectFit
{
  double e50 = 0.0, e90 = 0.0, e100 = 0.0; // mm
  double within1mm = 0.0, within2mm = 0.0; // fraction of the ROC's landmarks
};

SubjectFit subjectFit(const Patch& roc, const Patch& plate);

/// The result for one plate count.
struct Clustering
{
  int plates = 0;
  std::vector<int> cluster;   // per subject, 0 .. plates - 1
  std::vector<Patch> centres; // the plate templates
  /// The k-means objective: the mean over subjects of the mean squared landmark distance to
  /// the subject's centre (mm^2).
  double objective = 0.0;
  /// E_q of errata E14, averaged over subjects (mm).
  double e50 = 0.0, e90 = 0.0, e100 = 0.0;
  std::vector<SubjectFit> fits; // per subject, against its cluster's plate
};

struct ClusteringSettings
{
  int maxPlates = 20;              // n_t = 1 .. maxPlates (clipped to the number of subjects)
  int restarts = 10;               // fresh k-means++ starts per n_t, besides the warm start
  std::uint64_t seed = 1;          // the same seed gives the same clusters
  int maxIterations = 1000;        // Lloyd iterations per start
  std::function<bool()> keepGoing; // return false to cancel (throws CancelledError)
  ProgressCallback progress;
};

/// k-means of the aligned ROCs for every n_t. n_t = 1 starts at the mean; each n_t > 1 runs one
/// start from the n_t - 1 centres plus one k-means++ centre (so the objective never increases
/// with n_t) and `restarts` k-means++ starts, and keeps the best. Throws InvalidInputError for
/// an empty population or patches of different sizes.
std::vector<Clustering> clusterPatches(const std::vector<Patch>& aligned,
                                       const ClusteringSettings& settings);

/// Out-of-sample fit for one plate count: every subject fitted to the nearest plate of a set
/// designed without it (E_q averaged over the subjects, mm).
struct LeaveOneOutFit
{
  int plates = 0;
  double e50 = 0.0, e90 = 0.0, e100 = 0.0;
};

/// For each design of `designs` with fewer plates than subjects: each subject left out in turn,
/// its cluster's plate recomputed as the mean of the cluster's other subjects (a cluster of that
/// subject alone has no plate then), and the subject fitted to the plate whose centre lies
/// nearest to it (the k-means distance, as a subject of the design is given its cluster's
/// plate). The partition of the others is held as the design found it: clustering the others
/// afresh for every subject and plate count costs n times the design (12 minutes for 88
/// subjects against 8 s), and a partition rarely changes when one of many subjects leaves. The
/// patches stay as aligned with every subject (the alignment is a common frame). Needs at
/// least 2 subjects.
std::vector<LeaveOneOutFit> leaveOneOutFits(const std::vector<Patch>& aligned,
                                            const std::vector<Clustering>& designs);

/// The Lloyd iterations from given centres: (cluster, centres, objective) at convergence. An
/// emptied cluster takes the subject farthest from its centre.
Clustering lloyd(const std::vector<Patch>& aligned, std::vector<Patch> centres,
                 int maxIterations = 1000);

/// The adjusted Rand index of two labellings (1: identical up to renaming).
double adjustedRandIndex(const std::vector<int>& a, const std::vector<int>& b);

} // namespace tubular::plates
