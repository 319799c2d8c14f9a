// The stages of the correspondence (thesis §3.5, §3.6, §5.4.4): principal axes with the sign
// rules of errata E17, parameter rotations, full rigid alignment, then the non-rigid levels with
// the uniformity steps and the fold safeguard of errata E5.

#include "Shape/Correspondence.h"

#include "Core/Errors.h"
#include "Core/Parallel.h"
#include "Mesh/TriangleTree.h"
#include "Parameterization/CylindricalMap.h"
#include "Shape/Procrustes.h"
#include "Shape/RigidTransform.h"

#include <Eigen/Eigenvalues>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

namespace tubular::shape
{

using spline::ReparameterizationGrid;

namespace
{

double secondsSince(std::chrono::steady_clock::time_point start)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The surface sampled on a landmark grid, as a triangle mesh.
TriangleMesh surfaceMesh(const spline::CylindricalSurface& surface, const LandmarkGrid& grid)
{
  TriangleMesh mesh;
  mesh.V.resize(grid.count(), 3);
  for (int k = 0; k < grid.count(); ++k)
  {
    mesh.V.row(k) = surface.point(grid.parameters(k, 0), grid.parameters(k, 1)).transpose();
  }
  mesh.F = grid.faces();
  return mesh;
}

} // namespace

void areaMoments(const TriangleMesh& mesh, Eigen::Vector3d& centroid, Eigen::Matrix3d& covariance)
{
  double area = 0.0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (int f = 0; f < mesh.faceCount(); ++f)
  {
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)),
                          c = mesh.V.row(mesh.F(f, 2));
    const double A = 0.5 * (b - a).cross(c - a).norm();
    const Eigen::Vector3d s = a + b + c;
    area += A;
    first += A * s / 3.0;
    // Integral of x x^T over the triangle: A / 12 (a a^T + b b^T + c c^T + s s^T).
    second +=
        A / 12.0 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
  }
  centroid = first / area;
  covariance = second / area - centroid * centroid.transpose();
}

Eigen::Matrix3d principalRotation(const Eigen::Matrix3d& covariance)
{
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(covariance);
  Eigen::Matrix3d U;
  for (int k = 0; k < 3; ++k)
  {
    U.col(k) = eigen.eigenvectors().col(2 - k); // largest first
  }
  if (U.determinant() < 0.0)
  {
    U.col(2) = -U.col(2);
  }
  return U.transpose();
}

namespace
{

struct RigidCandidate
{
  // Rows: the principal directions with the long axis pointing from the first end to the
  // second, for the surface as given ([0]) and with its ends swapped ([1]).
  Eigen::Matrix3d axes[2];
  Eigen::Vector3d centre;                           // area-weighted centroid
  Eigen::Matrix<double, Eigen::Dynamic, 3> centred; // landmarks at angle 0, minus the centre
  TriangleMesh mesh;                                // the surface, centred
};

// diag(1, s, s) R: the two proper choices left once the long axis' sign is fixed.
Eigen::Matrix3d withSign(const Eigen::Matrix3d& axes, int sign)
{
  Eigen::Matrix3d R = axes;
  if (sign < 0)
  {
    R.row(1) = -R.row(1);
    R.row(2) = -R.row(2);
  }
  return R;
}

// Eq. 3.22: sum of squared distances from the posed landmarks to a surface.
double closestPointError(const Eigen::Matrix<double, Eigen::Dynamic, 3>& centred,
                         const Eigen::Matrix3d& R, const TriangleTree& tree)
{
  double sum = 0.0;
  for (Eigen::Index k = 0; k < centred.rows(); ++k)
  {
    const double d = tree.closestPoint(R * centred.row(k).transpose()).distance;
    sum += d * d;
  }
  return sum;
}

// Landmarks of a subject at rotation R and parameter rotation `angle`, centred.
Eigen::Matrix<double, Eigen::Dynamic, 3> posedLandmarks(const CorrespondenceSubject& subject,
                                                        const LandmarkGrid& grid,
                                                        const Eigen::Matrix3d& R, double angle)
{
  Eigen::Matrix<double, Eigen::Dynamic, 3> out(grid.count(), 3);
  for (int k = 0; k < grid.count(); ++k)
  {
    out.row(k) = (R * (subject.surface.point(grid.parameters(k, 0) + angle, grid.parameters(k, 1)) -
                       subject.centre))
                     .transpose();
  }
  return out;
}

// A subject's surface either way round.
struct BothWays
{
  const CorrespondenceSubject* given;
  CorrespondenceSubject reversed;
  const CorrespondenceSubject& operator[](int orientation) const
  {
    return orientation ? reversed : *given;
  }
};

struct StartPose
{
  int orientation = 0; // 1: ends swapped
  int sign = 1;
  double angle = 0.0;
};

// The end order (when free), axis sign and parameter rotation (on a grid of `steps` angles) that
// bring a subject's landmarks closest to `target`.
void bestStart(const BothWays& subject, const RigidCandidate& candidate, const LandmarkGrid& grid,
               const Eigen::Matrix<double, Eigen::Dynamic, 3>& target, int steps, StartPose& start)
{
  double best = std::numeric_limits<double>::infinity();
  const int orientations = subject.given->orientationFixed ? 1 : 2;
  for (int o = 0; o < orientations; ++o)
  {
    for (int s : {1, -1})
    {
      const Eigen::Matrix3d R = withSign(candidate.axes[o], s);
      for (int m = 0; m < steps; ++m)
      {
        const double phi = kTwoPi * m / steps;
        const double error = (posedLandmarks(subject[o], grid, R, phi) - target).squaredNorm();
        if (error < best)
        {
          best = error;
          start = {o, s, phi};
        }
      }
    }
  }
}

struct RigidStart
{
  std::vector<SubjectPose> poses;
  std::vector<char> reversed;
  int reference = 0;
};

// Principal axes (§3.5.1 with errata E17) against a medoid reference, then the end order (both
// tried, errata E17's warning: closest points alone cannot tell the ends of a near-symmetric
// tube), the axis sign and the parameter rotation of each subject by a grid search on the
// landmark distances, against the reference and then twice against the mean.
RigidStart principalAxesStart(const std::vector<BothWays>& subjects, int threads)
{
  const int ns = static_cast<int>(subjects.size());
  const double h = subjects.front().given->surface.length;
  const LandmarkGrid meshGrid = landmarkGrid(2000, h);
  const LandmarkGrid grid = landmarkGrid(250, h);
  std::vector<RigidCandidate> candidates(ns);
  parallelFor(ns, threads,
              [&](int i)
              {
                const CorrespondenceSubject& subject = *subjects[i].given;
                RigidCandidate& c = candidates[i];
                c.mesh = surfaceMesh(subject.surface, meshGrid);
                Eigen::Matrix3d covariance;
                areaMoments(c.mesh, c.centre, covariance);
                c.centre = subject.centre;
                // Columns: the principal directions, largest first, right-handed.
                Eigen::Matrix3d U = principalRotation(covariance).transpose();
                // The first end lies on the negative side of the long axis.
                Eigen::Vector3d firstEnd = Eigen::Vector3d::Zero();
                for (int m = 0; m < 64; ++m)
                {
                  firstEnd += subject.surface.point(kTwoPi * m / 64, 0.0);
                }
                firstEnd /= 64.0;
                if (U.col(0).dot(firstEnd - c.centre) > 0.0)
                {
                  U.col(0) = -U.col(0);
                  U.col(1) = -U.col(1);
                }
                c.axes[0] = U.transpose();
                // Ends swapped: the long axis turns round (a half turn about the third axis).
                c.axes[1] = c.axes[0];
                c.axes[1].row(0) = -c.axes[1].row(0);
                c.axes[1].row(1) = -c.axes[1].row(1);
                c.centred = posedLandmarks(subject, grid, Eigen::Matrix3d::Identity(), 0.0);
                c.mesh.V = c.mesh.V.rowwise() - c.centre.transpose();
              });
  // The medoid by Eq. 3.22: the subject the others fit best in their best proper pose. A subject
  // whose end order is given is preferred as the reference, so that the others follow it.
  const bool anyFixed = std::any_of(subjects.begin(), subjects.end(),
                                    [](const BothWays& s) { return s.given->orientationFixed; });
  std::vector<double> totals(ns, std::numeric_limits<double>::infinity());
  parallelFor(ns, threads,
              [&](int r)
              {
                if (anyFixed && !subjects[r].given->orientationFixed)
                {
                  return;
                }
                TriangleMesh posed = candidates[r].mesh;
                posed.V = (posed.V * candidates[r].axes[0].transpose()).eval();
                const TriangleTree tree(posed.V, posed.F);
                totals[r] = 0.0;
                for (int i = 0; i < ns; ++i)
                {
                  if (i == r)
                  {
                    continue;
                  }
                  double best = std::numeric_limits<double>::infinity();
                  for (int o = 0; o < (subjects[i].given->orientationFixed ? 1 : 2); ++o)
                  {
                    for (int s : {1, -1})
                    {
                      best = std::min(best,
                                      closestPointError(candidates[i].centred,
                                                        withSign(candidates[i].axes[o], s), tree));
                    }
                  }
                  totals[r] += best;
                }
              });
  RigidStart start;
  start.reference =
      static_cast<int>(std::min_element(totals.begin(), totals.end()) - totals.begin());
  std::vector<StartPose> poses(ns);
  const Eigen::Matrix<double, Eigen::Dynamic, 3> reference =
      posedLandmarks(subjects[start.reference][0], grid, candidates[start.reference].axes[0], 0.0);
  parallelFor(ns, threads,
              [&](int i)
              {
                if (i != start.reference)
                {
                  bestStart(subjects[i], candidates[i], grid, reference, 72, poses[i]);
                }
              });
  for (int pass = 0; pass < 2; ++pass)
  {
    Eigen::Matrix<double, Eigen::Dynamic, 3> mean =
        Eigen::Matrix<double, Eigen::Dynamic, 3>::Zero(grid.count(), 3);
    for (int i = 0; i < ns; ++i)
    {
      const StartPose& p = poses[i];
      mean += posedLandmarks(subjects[i][p.orientation], grid,
                             withSign(candidates[i].axes[p.orientation], p.sign), p.angle);
    }
    mean /= ns;
    parallelFor(ns, threads,
                [&](int i) { bestStart(subjects[i], candidates[i], grid, mean, 72, poses[i]); });
  }
  start.poses.resize(ns);
  start.reversed.assign(ns, 0);
  for (int i = 0; i < ns; ++i)
  {
    const StartPose& p = poses[i];
    start.reversed[i] = static_cast<char>(p.orientation);
    start.poses[i].quaternion =
        quaternionOfRotation(withSign(candidates[i].axes[p.orientation], p.sign));
    start.poses[i].angle = p.angle;
  }
  return start;
}

double populationScale(const std::vector<CorrespondenceSubject>& subjects)
{
  const LandmarkGrid grid = landmarkGrid(400, subjects.front().surface.length);
  double sum = 0.0;
  for (const auto& s : subjects)
  {
    sum += std::sqrt(posedLandmarks(s, grid, Eigen::Matrix3d::Identity(), 0.0).squaredNorm() /
                     grid.count());
  }
  return std::max(1e-9, sum / subjects.size());
}

// Swaps the ends of every subject at once: the landmark grid maps onto itself (i -> -i,
// j -> along - 1 - j), so mu and the rigid poses stay and the parameter rotations change sign.
void reverseAll(std::vector<CorrespondenceSubject>& work, const std::vector<BothWays>& both,
                std::vector<char>& reversed, std::vector<SubjectPose>& poses)
{
  for (size_t i = 0; i < work.size(); ++i)
  {
    reversed[i] = static_cast<char>(!reversed[i]);
    work[i] = both[i][reversed[i]];
    poses[i].angle = -poses[i].angle;
  }
}

// What a level adds to a subject's pose: its reparameterization grid, rhobar and the barrier
// (all null for the rigid stage).
// End orders whose margin after the one-subject tries is below this are tried once more with
// the whole population free (at most kJointRetries of them, the closest first): the margin
// between a subject's right and wrong order on populations with a feature that slides along the
// tubes is a few tenths where one-subject tries get it wrong, and above 1 where they get it
// right.
constexpr double kJointRetryMargin = 1.0;
constexpr size_t kJointRetries = 8;
// Iterations of each such try; the order kept is then optimized in full.
constexpr int kJointRetryIterations = 300;

struct LevelMaps
{
  const ReparameterizationGrid* grid = nullptr;
  const ReparameterizationGrid* global = nullptr;
  Eigen::VectorXd globalParameters;
  double barrier = 0.0;
};

// The landmark matrix of a state.
LandmarkMatrix stateLandmarks(const std::vector<CorrespondenceSubject>& work,
                              const LandmarkGrid& grid, const std::vector<SubjectPose>& poses,
                              const CorrespondenceSettings& settings, const LevelMaps& maps)
{
  CorrespondenceObjective objective(work, grid, maps.grid, maps.global, settings,
                                    CorrespondenceObjective::Rotation);
  return objective.landmarks(poses, maps.globalParameters);
}

// The best pose of one subject with the others fixed, from `pose`: mu and the pose.
double bestSubjectPose(const LandmarkMatrix& X, int i, const CorrespondenceSubject& subject,
                       const LandmarkGrid& grid, const CorrespondenceSettings& settings,
                       double scale, const LevelMaps& maps, SubjectPose& pose)
{
  SubjectPoseObjective objective(X, i, subject, grid, settings, scale, maps.grid, maps.global,
                                 maps.globalParameters);
  if (maps.grid)
  {
    objective.setBarrier(maps.barrier);
  }
  Eigen::VectorXd x = objective.pack(pose);
  MinimizerSettings m;
  m.maxIterations = std::min(maps.grid ? 1000 : 200, settings.maxIterations);
  m.gradientTolerance = settings.gradientTolerance / std::sqrt(X.cols() - 1.0); // errata E1
  m.keepGoing = settings.keepGoing;
  const MinimizerResult r = minimize(std::ref(objective), x, m);
  if (r.cancelled)
  {
    throw SolverError("the run was cancelled");
  }
  pose = objective.unpack(x);
  pose.quaternion.normalize();
  return r.value;
}

// A start for `subject` (already the other way round) against the mean of the others in the
// model frame: for each of 72 parameter rotations, the best rotation and translation of its
// landmarks onto the mean's (Kabsch); the rotation of least distance.
SubjectPose otherWayStart(const LandmarkMatrix& X, int i, const CorrespondenceSubject& subject,
                          const LandmarkGrid& grid, const LevelMaps& maps)
{
  const int ns = static_cast<int>(X.cols());
  const int np = grid.count();
  PointSet target(np, 3);
  const Eigen::VectorXd mean = (X.rowwise().sum() - X.col(i)) / static_cast<double>(ns - 1);
  for (int k = 0; k < np; ++k)
  {
    target.row(k) = mean.segment<3>(3 * k).transpose();
  }
  double best = std::numeric_limits<double>::infinity();
  SubjectPose start;
  start.deformation =
      maps.grid ? Eigen::VectorXd::Zero(maps.grid->parameterCount()) : Eigen::VectorXd();
  for (int m = 0; m < 72; ++m)
  {
    const double phi = kTwoPi * m / 72;
    const PointSet y = posedLandmarks(subject, grid, Eigen::Matrix3d::Identity(), phi);
    const RigidMotion motion = procrustes(y, target);
    const double error = (motion.apply(y) - target).squaredNorm();
    if (error < best)
    {
      best = error;
      start.quaternion = quaternionOfRotation(motion.rotation);
      start.translation = motion.translation;
      start.angle = phi;
    }
  }
  return start;
}

// One pass of the end-order decision by the correspondence objective itself (Gauss-Seidel, in
// subject order): each subject's pose (rigid, or with its deformation at a level) is optimized
// against the others as it is and the other way round; the lower mu is kept (a subject whose
// order is given is only measured). Returns the number of subjects turned round.
int reviseOrientations(std::vector<CorrespondenceSubject>& work, const std::vector<BothWays>& both,
                       std::vector<char>& reversed, std::vector<SubjectPose>& poses,
                       const LandmarkGrid& grid, const CorrespondenceSettings& settings,
                       double scale, const LevelMaps& maps, std::vector<OrientationReport>& reports)
{
  const int ns = static_cast<int>(work.size());
  LandmarkMatrix X = stateLandmarks(work, grid, poses, settings, maps);
  int turned = 0;
  for (int i = 0; i < ns; ++i)
  {
    SubjectPose same = poses[i];
    SubjectPose other;
    double muSame = 0.0, muOther = 0.0;
    const CorrespondenceSubject& otherWay = both[i][!reversed[i]];
    parallelFor(2, settings.threads,
                [&](int which)
                {
                  CorrespondenceSettings single = settings;
                  single.threads = 1;
                  if (which == 0)
                  {
                    muSame = bestSubjectPose(X, i, work[i], grid, single, scale, maps, same);
                  }
                  else
                  {
                    other = otherWayStart(X, i, otherWay, grid, maps);
                    muOther = bestSubjectPose(X, i, otherWay, grid, single, scale, maps, other);
                  }
                });
    OrientationReport& report = reports[i];
    report.fixed = both[i].given->orientationFixed;
    if (!report.fixed && muOther < muSame)
    {
      reversed[i] = static_cast<char>(!reversed[i]);
      work[i] = otherWay;
      poses[i] = other;
      report.margin = muSame - muOther;
      ++turned;
    }
    else
    {
      report.margin = muOther - muSame;
    }
    report.reversed = reversed[i] != 0;
    report.clear = report.margin >= settings.orientationMargin;
    SubjectPoseObjective update(X, i, work[i], grid, settings, scale, maps.grid, maps.global,
                                maps.globalParameters);
    X.col(i) = update.landmarks(poses[i]);
  }
  return turned;
}

std::string number(double value, int digits = 3)
{
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", digits, value);
  return text;
}

// Rotations, translations and parameter rotations (Eq. 3.27), from `poses`.
MinimizerResult fullRigid(const std::vector<CorrespondenceSubject>& work, const LandmarkGrid& grid,
                          const CorrespondenceSettings& settings,
                          const MinimizerSettings& minimizer, double scale,
                          std::vector<SubjectPose>& poses)
{
  CorrespondenceObjective full(work, grid, nullptr, nullptr, settings,
                               CorrespondenceObjective::Rotation |
                                   CorrespondenceObjective::Translation |
                                   CorrespondenceObjective::Angle);
  full.setTranslationScale(scale);
  Eigen::VectorXd global;
  full.setState(poses, global);
  Eigen::VectorXd x = full.pack(poses, global);
  const MinimizerResult r = minimize(std::ref(full), x, minimizer);
  full.unpack(x, poses, global);
  for (auto& pose : poses)
  {
    pose.quaternion.normalize();
  }
  return r;
}

} // namespace

void prepareSubjects(std::vector<CorrespondenceSubject>& subjects)
{
  for (auto& s : subjects)
  {
    const TriangleMesh mesh = surfaceMesh(s.surface, landmarkGrid(4000, s.surface.length));
    Eigen::Matrix3d covariance;
    areaMoments(mesh, s.centre, covariance);
  }
}

namespace
{

struct Run
{
  Run(const CorrespondenceSettings& s, const std::vector<CorrespondenceSubject>& subjects)
      : settings(s), work(subjects), h(subjects.front().surface.length)
  {
  }
  const CorrespondenceSettings& settings;
  std::vector<BothWays> both;
  std::vector<CorrespondenceSubject> work; // each subject the way round it is used
  double h = 0.0;
  double scale = 1.0;
  MinimizerSettings minimizer;
  CorrespondenceResult result;
  std::vector<double> weights;
  double totalWeight = 0.0, done = 0.0;

  void progress(double fraction, const std::string& stage) const
  {
    if (settings.progress)
    {
      settings.progress(fraction, stage);
    }
  }
  void warn(const std::string& text) { result.warnings.push_back(text); }
  bool rigidStage();
  bool level(int L);
};

// Principal axes, parameter rotations (Eq. 3.26), full alignment (Eq. 3.27), then each subject's
// end order by mu, and the full alignment again when one turned round. False when cancelled.
bool Run::rigidStage()
{
  const int ns = static_cast<int>(both.size());
  const auto start = std::chrono::steady_clock::now();
  progress(0.0, "rigid alignment: principal axes and end orders");
  RigidStart rigid = principalAxesStart(both, settings.threads);
  result.reference = rigid.reference;
  std::vector<char> reversed = rigid.reversed;
  for (int i = 0; i < ns; ++i)
  {
    work[i] = both[i][reversed[i]];
  }
  const LandmarkGrid rigidGrid = landmarkGrid(settings.rigidLandmarks, h);
  std::vector<SubjectPose> poses = rigid.poses;
  StageReport report;
  report.name = "rigid";
  report.landmarks = rigidGrid.count();
  report.barrier = settings.minimumDeterminant;
  result.orientations.assign(ns, OrientationReport{});
  for (int i = 0; i < ns; ++i)
  {
    result.orientations[i].fixed = both[i].given->orientationFixed;
    result.orientations[i].reversed = reversed[i] != 0;
    // Unknown until the end orders are tried by mu below.
    result.orientations[i].margin = std::numeric_limits<double>::quiet_NaN();
    result.orientations[i].clear = false;
  }
  try
  {
    progress(0.02 / totalWeight, "rigid alignment: parameter rotations");
    CorrespondenceObjective angles(work, rigidGrid, nullptr, nullptr, settings,
                                   CorrespondenceObjective::Angle);
    Eigen::VectorXd global;
    angles.setState(poses, global);
    report.descriptionLengthBefore = angles.descriptionLength(poses, global);
    Eigen::VectorXd x = angles.pack(poses, global);
    MinimizerResult r = minimize(std::ref(angles), x, minimizer);
    angles.unpack(x, poses, global);
    report.iterations += r.iterations;
    report.evaluations += r.evaluations;
    if (r.cancelled)
    {
      return false;
    }
    // Rotations, translations and parameter rotations together (Eq. 3.27); false when cancelled.
    const auto alignAll = [&]()
    {
      const MinimizerResult all = fullRigid(work, rigidGrid, settings, minimizer, scale, poses);
      report.iterations += all.iterations;
      report.evaluations += all.evaluations;
      report.gradientNorm = all.gradientNorm;
      report.stop = all.stop;
      return !all.cancelled;
    };
    progress(0.4 / totalWeight, "rigid alignment: rotations, translations and parameter rotations");
    if (!alignAll())
    {
      return false;
    }
    for (int pass = 0; pass < 3; ++pass)
    {
      progress((0.7 + 0.1 * pass) / totalWeight,
               "rigid alignment: each subject's end order by its description length");
      const int turned = reviseOrientations(work, both, reversed, poses, rigidGrid, settings, scale,
                                            LevelMaps{}, result.orientations);
      if (turned == 0)
      {
        break;
      }
      if (!alignAll())
      {
        return false;
      }
    }
    // Which end comes first for the population as a whole has no meaning of its own: the
    // subjects' own first ends, by majority (the reference's on a tie), unless the table gives
    // some (those never turn).
    int turnedRound = 0;
    for (char r : reversed)
    {
      turnedRound += r ? 1 : 0;
    }
    const bool anyFixed = std::any_of(both.begin(), both.end(),
                                      [](const BothWays& b) { return b.given->orientationFixed; });
    if (!anyFixed && (2 * turnedRound > ns || (2 * turnedRound == ns && reversed[rigid.reference])))
    {
      reverseAll(work, both, reversed, poses);
      for (int i = 0; i < ns; ++i)
      {
        result.orientations[i].reversed = reversed[i] != 0;
      }
    }
  }
  catch (const SolverError& error)
  {
    if (settings.keepGoing && !settings.keepGoing())
    {
      return false;
    }
    report.failed = true;
    report.stop = std::string("failed: ") + error.what();
    warn("the rigid stage could not proceed (" + std::string(error.what()) +
         "); the model uses the principal-axes start");
  }
  CorrespondenceObjective measure(work, rigidGrid, nullptr, nullptr, settings, 0);
  report.descriptionLength = measure.descriptionLength(poses, Eigen::VectorXd());
  report.seconds = secondsSince(start);
  report.secondsPerEvaluation = report.seconds / std::max(1, report.evaluations);
  result.stages.push_back(report);
  result.states.push_back({"rigid", 0, poses, Eigen::VectorXd(), reversed});
  return true;
}

// Level L (Eq. 3.29) between two uniformity steps (Eq. 5.13), from the last state kept. A level
// whose start is already closer to a fold than the barrier runs with a lower barrier (said); a
// level that cannot proceed, or ends folded, is not kept (said), and later levels do not run.
// Returns false when the levels stop (cancelled or not kept).
bool Run::level(int L)
{
  const auto start = std::chrono::steady_clock::now();
  const std::string name = "level-" + std::to_string(L);
  const ReparameterizationGrid grid = ReparameterizationGrid::forLevel(L, h);
  const CorrespondenceState& previous = result.states.back();
  std::vector<SubjectPose> levelPoses = previous.poses;
  std::vector<char> reversed = previous.reversed;
  // A level that is not kept leaves the end orders as the state before it has them.
  const std::vector<OrientationReport> orientationsBefore = result.orientations;
  const std::optional<ReparameterizationGrid> previousGrid = stateGrid(previous, h);
  for (auto& pose : levelPoses)
  {
    pose.deformation = previousGrid ? previousGrid->refine(pose.deformation)
                                    : Eigen::VectorXd::Zero(grid.parameterCount());
  }
  Eigen::VectorXd levelGlobal = previousGrid && previous.global.size()
                                    ? previousGrid->refine(previous.global)
                                    : Eigen::VectorXd::Zero(grid.parameterCount());
  const LandmarkGrid landmarks = landmarkGrid(settings.landmarks << (2 * (L - 1)), h);
  StageReport level;
  level.name = name;
  level.landmarks = landmarks.count();
  level.barrier = settings.minimumDeterminant;
  CorrespondenceObjective objective(
      work, landmarks, &grid, &grid, settings,
      CorrespondenceObjective::Rotation | CorrespondenceObjective::Translation |
          CorrespondenceObjective::Angle | CorrespondenceObjective::Deformation);
  objective.setTranslationScale(scale);
  const FoldCheckGrid check = foldCheckGrid(settings, h);
  const auto smallestDeterminant = [&]()
  {
    return std::min(
        objective.minimumDeterminant(levelPoses),
        grid.minimumJacobianDeterminant(grid.expand(levelGlobal), check.around, check.along));
  };
  // The refinement is exact and the check positions are those of the previous level, so the
  // start is as far from a fold as the previous level's end; rounding at the barrier itself is
  // the only way in which it can fall below it.
  const double startDeterminant = smallestDeterminant();
  if (startDeterminant < level.barrier)
  {
    level.barrier = 0.5 * std::max(0.0, startDeterminant);
    warn(name + " starts at det J = " + number(startDeterminant, 4) + " (below the barrier " +
         number(settings.minimumDeterminant, 3) + "); it ran with the barrier " +
         number(level.barrier, 4));
  }
  objective.setBarrier(level.barrier);
  const auto fail = [&](const std::string& why)
  {
    result.orientations = orientationsBefore;
    level.failed = true;
    level.stop = "failed: " + why;
    level.seconds = secondsSince(start);
    result.stages.push_back(level);
    result.note =
        name + " could not proceed (" + why + "); the model uses " + result.states.back().stage;
    warn(result.note);
    return false;
  };
  if (!(startDeterminant > 0.0))
  {
    return fail("its start is folded (det J = " + number(startDeterminant, 4) + ")");
  }
  const auto uniformity = [&](bool first)
  {
    UniformityObjective step(work, landmarks, &grid, grid, levelPoses, settings);
    step.setBarrier(level.barrier);
    if (first)
    {
      level.meanStretchBefore = step.meanStretch(levelGlobal);
    }
    if (settings.uniformSampling)
    {
      MinimizerSettings m = minimizer;
      m.maxIterations = std::min(100, settings.maxIterations);
      const MinimizerResult r = minimize(step, levelGlobal, m);
      level.evaluations += r.evaluations;
      if (r.cancelled)
      {
        result.cancelled = true;
      }
    }
    level.meanStretch = step.meanStretch(levelGlobal);
  };
  // All subjects' blocks at once (Eq. 3.29); false when cancelled.
  const auto optimizeJointly = [&](int iterations)
  {
    objective.setState(levelPoses, levelGlobal);
    Eigen::VectorXd x = objective.pack(levelPoses, levelGlobal);
    MinimizerSettings m = minimizer;
    m.maxIterations = iterations;
    m.gradientTolerance = minimizer.gradientTolerance * std::pow(2.0, -L);
    const MinimizerResult r = minimize(std::ref(objective), x, m);
    objective.unpack(x, levelPoses, levelGlobal);
    for (auto& pose : levelPoses)
    {
      pose.quaternion.normalize();
    }
    level.iterations += r.iterations;
    level.evaluations += r.evaluations;
    level.gradientNorm = r.gradientNorm;
    level.stop = r.stop;
    if (r.cancelled)
    {
      result.cancelled = true;
    }
    return !r.cancelled;
  };
  // The end orders once more, now that each subject may deform: a feature that slides along
  // the tubes (which the rigid stage could only match by turning a subject round) no longer
  // decides, the features that keep their place do. Each subject is tried against the others
  // after the level's optimization.
  const auto reviseAtLevel = [&]()
  {
    progress(done / totalWeight,
             "correspondence: level 1, each subject's end order by its description length");
    const LevelMaps maps{&grid, &grid, levelGlobal, level.barrier};
    return reviseOrientations(work, both, reversed, levelPoses, landmarks, settings, scale, maps,
                              result.orientations);
  };
  // The subjects whose other end order came close, tried once more with the whole population
  // free: the closest k turned round together (k = 1, 2, ...: subjects given the wrong way
  // round tend to come as a group that fits itself), the level optimized jointly, the lowest mu
  // kept. The one-subject tries above cannot see an end order that only pays once the others'
  // maps have adapted to it. False when cancelled.
  const auto reviseJointly = [&]()
  {
    std::vector<int> close;
    for (int i = 0; i < static_cast<int>(work.size()); ++i)
    {
      const OrientationReport& o = result.orientations[i];
      if (!o.fixed && std::isfinite(o.margin) && o.margin < kJointRetryMargin)
      {
        close.push_back(i);
      }
    }
    std::sort(close.begin(), close.end(),
              [&](int a, int b)
              { return result.orientations[a].margin < result.orientations[b].margin; });
    if (close.size() > kJointRetries)
    {
      close.resize(kJointRetries);
    }
    objective.setState(levelPoses, levelGlobal);
    const double before = objective.descriptionLength(levelPoses, levelGlobal);
    const std::vector<SubjectPose> keptPoses = levelPoses;
    const Eigen::VectorXd keptGlobal = levelGlobal;
    const std::vector<char> keptReversed = reversed;
    double best = before;
    size_t bestCount = 0;
    std::vector<SubjectPose> bestPoses;
    Eigen::VectorXd bestGlobal;
    const auto turnRound = [&](size_t count)
    {
      levelPoses = keptPoses;
      levelGlobal = keptGlobal;
      reversed = keptReversed;
      for (size_t c = 0; c < count; ++c)
      {
        const int i = close[c];
        reversed[i] = static_cast<char>(!reversed[i]);
      }
      for (size_t i = 0; i < work.size(); ++i)
      {
        work[i] = both[i][reversed[i]];
      }
      const LevelMaps maps{&grid, &grid, levelGlobal, level.barrier};
      const LandmarkMatrix X = stateLandmarks(work, landmarks, levelPoses, settings, maps);
      for (size_t c = 0; c < count; ++c)
      {
        levelPoses[close[c]] = otherWayStart(X, close[c], work[close[c]], landmarks, maps);
      }
    };
    for (size_t count = 1; count <= close.size(); ++count)
    {
      progress(done / totalWeight, "correspondence: level 1, the " + std::to_string(count) +
                                       " closest end orders tried the other way round");
      turnRound(count);
      if (!optimizeJointly(std::min(kJointRetryIterations, settings.maxIterations)))
      {
        return false;
      }
      objective.setState(levelPoses, levelGlobal);
      const double mu = objective.descriptionLength(levelPoses, levelGlobal);
      if (mu < best)
      {
        best = mu;
        bestCount = count;
        bestPoses = levelPoses;
        bestGlobal = levelGlobal;
      }
    }
    // The state kept, with every subject's end order as it is there.
    levelPoses = keptPoses;
    levelGlobal = keptGlobal;
    reversed = keptReversed;
    for (size_t c = 0; c < bestCount; ++c)
    {
      reversed[close[c]] = static_cast<char>(!reversed[close[c]]);
    }
    for (size_t i = 0; i < work.size(); ++i)
    {
      work[i] = both[i][reversed[i]];
    }
    if (bestCount > 0)
    {
      levelPoses = bestPoses;
      levelGlobal = bestGlobal;
      if (!optimizeJointly(settings.maxIterations))
      {
        return false;
      }
      for (size_t c = 0; c < bestCount; ++c)
      {
        result.orientations[close[c]].reversed = reversed[close[c]] != 0;
      }
      // The margins, measured again against the population as it now is.
      if (reviseAtLevel() > 0 && !optimizeJointly(settings.maxIterations))
      {
        return false;
      }
    }
    return true;
  };
  try
  {
    progress(done / totalWeight, "correspondence: level " + std::to_string(L));
    uniformity(true);
    if (result.cancelled)
    {
      return false;
    }
    objective.setState(levelPoses, levelGlobal);
    level.descriptionLengthBefore = objective.descriptionLength(levelPoses, levelGlobal);
    if (!optimizeJointly(settings.maxIterations))
    {
      return false;
    }
    if (L == 1 && reviseAtLevel() > 0 && !optimizeJointly(settings.maxIterations))
    {
      return false;
    }
    if (L == 1 && !reviseJointly())
    {
      return false;
    }
    uniformity(false);
    if (result.cancelled)
    {
      return false;
    }
  }
  catch (const Error& error)
  {
    if (settings.keepGoing && !settings.keepGoing())
    {
      result.cancelled = true;
      return false;
    }
    return fail(error.what());
  }
  objective.setState(levelPoses, levelGlobal);
  level.descriptionLength = objective.descriptionLength(levelPoses, levelGlobal);
  level.minimumDeterminant = smallestDeterminant();
  level.seconds = secondsSince(start);
  level.secondsPerEvaluation = level.seconds / std::max(1, level.evaluations);
  result.stages.push_back(level);
  done += weights[L];
  if (level.minimumDeterminant < level.barrier)
  {
    result.orientations = orientationsBefore;
    result.note = name +
                  " was undone: its maps reach det J = " + number(level.minimumDeterminant, 4) +
                  " (< " + number(level.barrier, 4) + ") on the fold check grid; the model uses " +
                  result.states.back().stage;
    warn(result.note);
    return false;
  }
  result.states.push_back({name, L, levelPoses, levelGlobal, reversed});
  return true;
}

} // namespace

CorrespondenceResult optimizeCorrespondence(const std::vector<CorrespondenceSubject>& subjects,
                                            const CorrespondenceSettings& settings)
{
  const int ns = static_cast<int>(subjects.size());
  if (ns < 3)
  {
    throw InvalidInputError("a shape model needs at least 3 subjects (got " + std::to_string(ns) +
                            ")");
  }
  const double h = subjects.front().surface.length;
  for (const auto& s : subjects)
  {
    if (std::abs(s.surface.length - h) > 1e-9 * h)
    {
      throw InvalidInputError("every subject's domain must be rescaled to the same length h first");
    }
  }
  if (settings.levels < 0 || settings.levels > 5)
  {
    throw InvalidInputError("the number of levels must be between 0 and 5");
  }
  Run run(settings, subjects);
  run.both.resize(ns);
  for (int i = 0; i < ns; ++i)
  {
    run.both[i].given = &subjects[i];
    run.both[i].reversed = subjects[i];
    run.both[i].reversed.surface = reversedSurface(subjects[i].surface);
  }
  // Work of each stage for the progress bar: the rigid stages, then levels growing fourfold.
  run.weights = {1.0};
  for (int L = 1; L <= settings.levels; ++L)
  {
    run.weights.push_back(std::pow(3.0, L - 1));
  }
  for (double w : run.weights)
  {
    run.totalWeight += w;
  }
  run.scale = populationScale(subjects);
  run.minimizer.maxIterations = settings.maxIterations;
  run.minimizer.keepGoing = settings.keepGoing;
  // The tolerances of §3.7.3 (0.01, 0.01 2^-L) were met by the printed gradient, which errata E1
  // finds sqrt(n_s - 1) too large: the same stopping points for the true gradient are the
  // tolerances divided by sqrt(n_s - 1).
  run.minimizer.gradientTolerance = settings.gradientTolerance / std::sqrt(ns - 1.0);
  try
  {
    if (!run.rigidStage())
    {
      run.result.cancelled = true;
      return run.result;
    }
  }
  catch (const SolverError&)
  {
    if (settings.keepGoing && !settings.keepGoing())
    {
      run.result.cancelled = true;
      return run.result;
    }
    throw;
  }
  run.done += run.weights[0];
  for (int L = 1; L <= settings.levels; ++L)
  {
    if (!run.level(L))
    {
      break;
    }
  }
  if (!run.result.cancelled)
  {
    run.progress(1.0, "correspondence: done");
  }
  return std::move(run.result);
}

} // namespace tubular::shape
