// The stages of the correspondence (thesis §3.5, §3.6, §5.4.4): principal axes with the sign
// rules of errata E17, parameter rotations, full rigid alignment, then the non-rigid levels with
// the uniformity steps and the fold safeguard of errata E5.

#include "Shape/Correspondence.h"

#include "Core/Errors.h"
#include "Core/Parallel.h"
#include "Mesh/TriangleTree.h"
#include "Parameterization/CylindricalMap.h"
#include "Shape/RigidTransform.h"

#include <Eigen/Eigenvalues>

#include <chrono>
#include <cmath>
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
  Eigen::Matrix3d axes;   // rows: the principal directions with the long axis' sign fixed
  Eigen::Vector3d centre; // area-weighted centroid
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

// The parameter rotation (on a grid of `steps` angles) and axis sign that bring a subject's
// landmarks closest to `target`.
void bestAngleAndSign(const CorrespondenceSubject& subject, const RigidCandidate& candidate,
                      const LandmarkGrid& grid,
                      const Eigen::Matrix<double, Eigen::Dynamic, 3>& target, int steps, int& sign,
                      double& angle)
{
  double best = std::numeric_limits<double>::infinity();
  for (int s : {1, -1})
  {
    const Eigen::Matrix3d R = withSign(candidate.axes, s);
    for (int m = 0; m < steps; ++m)
    {
      const double phi = kTwoPi * m / steps;
      const double error = (posedLandmarks(subject, grid, R, phi) - target).squaredNorm();
      if (error < best)
      {
        best = error;
        sign = s;
        angle = phi;
      }
    }
  }
}

struct RigidStart
{
  std::vector<SubjectPose> poses;
  int reference = 0;
};

// Principal axes (§3.5.1 with errata E17), the sign choices against a medoid reference and then
// the mean, and each subject's parameter rotation by a grid search on the landmark distances.
RigidStart principalAxesStart(const std::vector<CorrespondenceSubject>& subjects, int threads)
{
  const int ns = static_cast<int>(subjects.size());
  const double h = subjects.front().surface.length;
  const LandmarkGrid meshGrid = landmarkGrid(2000, h);
  const LandmarkGrid grid = landmarkGrid(250, h);
  std::vector<RigidCandidate> candidates(ns);
  parallelFor(ns, threads,
              [&](int i)
              {
                RigidCandidate& c = candidates[i];
                c.mesh = surfaceMesh(subjects[i].surface, meshGrid);
                Eigen::Matrix3d covariance;
                areaMoments(c.mesh, c.centre, covariance);
                c.centre = subjects[i].centre;
                // Columns: the principal directions, largest first, right-handed.
                Eigen::Matrix3d U = principalRotation(covariance).transpose();
                // The first end lies on the negative side of the long axis.
                Eigen::Vector3d firstEnd = Eigen::Vector3d::Zero();
                for (int m = 0; m < 64; ++m)
                {
                  firstEnd += subjects[i].surface.point(kTwoPi * m / 64, 0.0);
                }
                firstEnd /= 64.0;
                if (U.col(0).dot(firstEnd - c.centre) > 0.0)
                {
                  U.col(0) = -U.col(0);
                  U.col(1) = -U.col(1);
                }
                c.axes = U.transpose();
                c.centred = posedLandmarks(subjects[i], grid, Eigen::Matrix3d::Identity(), 0.0);
                c.mesh.V = c.mesh.V.rowwise() - c.centre.transpose();
              });
  // The medoid by Eq. 3.22: the subject the others fit best with their best sign.
  std::vector<double> totals(ns, 0.0);
  parallelFor(
      ns, threads,
      [&](int r)
      {
        TriangleMesh posed = candidates[r].mesh;
        posed.V = (posed.V * candidates[r].axes.transpose()).eval();
        const TriangleTree tree(posed.V, posed.F);
        for (int i = 0; i < ns; ++i)
        {
          if (i != r)
          {
            totals[r] += std::min(
                closestPointError(candidates[i].centred, withSign(candidates[i].axes, 1), tree),
                closestPointError(candidates[i].centred, withSign(candidates[i].axes, -1), tree));
          }
        }
      });
  RigidStart start;
  start.reference =
      static_cast<int>(std::min_element(totals.begin(), totals.end()) - totals.begin());
  std::vector<int> signs(ns, 1);
  std::vector<double> angles(ns, 0.0);
  {
    TriangleMesh posed = candidates[start.reference].mesh;
    posed.V = (posed.V * candidates[start.reference].axes.transpose()).eval();
    const TriangleTree tree(posed.V, posed.F);
    parallelFor(ns, threads,
                [&](int i)
                {
                  if (i != start.reference)
                  {
                    signs[i] = closestPointError(candidates[i].centred,
                                                 withSign(candidates[i].axes, 1), tree) <=
                                       closestPointError(candidates[i].centred,
                                                         withSign(candidates[i].axes, -1), tree)
                                   ? 1
                                   : -1;
                  }
                });
  }
  // Parameter rotations against the reference, then sign and rotation against the mean (twice).
  const Eigen::Matrix<double, Eigen::Dynamic, 3> reference =
      posedLandmarks(subjects[start.reference], grid, candidates[start.reference].axes, 0.0);
  parallelFor(ns, threads,
              [&](int i)
              {
                if (i != start.reference)
                {
                  bestAngleAndSign(subjects[i], candidates[i], grid, reference, 72, signs[i],
                                   angles[i]);
                }
              });
  for (int pass = 0; pass < 2; ++pass)
  {
    Eigen::Matrix<double, Eigen::Dynamic, 3> mean =
        Eigen::Matrix<double, Eigen::Dynamic, 3>::Zero(grid.count(), 3);
    for (int i = 0; i < ns; ++i)
    {
      mean += posedLandmarks(subjects[i], grid, withSign(candidates[i].axes, signs[i]), angles[i]);
    }
    mean /= ns;
    parallelFor(ns, threads,
                [&](int i) {
                  bestAngleAndSign(subjects[i], candidates[i], grid, mean, 72, signs[i], angles[i]);
                });
  }
  start.poses.resize(ns);
  for (int i = 0; i < ns; ++i)
  {
    start.poses[i].quaternion = quaternionOfRotation(withSign(candidates[i].axes, signs[i]));
    start.poses[i].angle = angles[i];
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
  const auto progress = [&](double fraction, const std::string& stage)
  {
    if (settings.progress)
    {
      settings.progress(fraction, stage);
    }
  };
  // Work of each stage for the progress bar: the rigid stages, then levels growing fourfold.
  std::vector<double> weights{1.0};
  for (int L = 1; L <= settings.levels; ++L)
  {
    weights.push_back(std::pow(3.0, L - 1));
  }
  double totalWeight = 0.0;
  for (double w : weights)
  {
    totalWeight += w;
  }
  double done = 0.0;
  const double scale = populationScale(subjects);
  CorrespondenceResult result;
  MinimizerSettings minimizer;
  minimizer.maxIterations = settings.maxIterations;
  minimizer.keepGoing = settings.keepGoing;
  minimizer.gradientTolerance = settings.gradientTolerance;

  // Rigid stage: principal axes, parameter rotations (Eq. 3.26), full alignment (Eq. 3.27).
  progress(0.0, "rigid alignment: principal axes");
  auto start = std::chrono::steady_clock::now();
  RigidStart rigid = principalAxesStart(subjects, settings.threads);
  result.reference = rigid.reference;
  const LandmarkGrid rigidGrid = landmarkGrid(settings.rigidLandmarks, h);
  std::vector<SubjectPose> poses = rigid.poses;
  Eigen::VectorXd global;
  StageReport report;
  report.name = "rigid";
  report.landmarks = rigidGrid.count();
  {
    progress(0.02 / totalWeight, "rigid alignment: parameter rotations");
    CorrespondenceObjective angles(subjects, rigidGrid, nullptr, nullptr, settings,
                                   CorrespondenceObjective::Angle);
    angles.setState(poses, global);
    report.descriptionLengthBefore = angles.descriptionLength(poses, global);
    Eigen::VectorXd x = angles.pack(poses, global);
    MinimizerResult r = minimize(std::ref(angles), x, minimizer);
    angles.unpack(x, poses, global);
    report.iterations += r.iterations;
    report.evaluations += r.evaluations;
    if (r.cancelled)
    {
      result.cancelled = true;
      return result;
    }
    progress(0.5 / totalWeight, "rigid alignment: rotations, translations and parameter rotations");
    CorrespondenceObjective full(subjects, rigidGrid, nullptr, nullptr, settings,
                                 CorrespondenceObjective::Rotation |
                                     CorrespondenceObjective::Translation |
                                     CorrespondenceObjective::Angle);
    full.setTranslationScale(scale);
    full.setState(poses, global);
    x = full.pack(poses, global);
    r = minimize(std::ref(full), x, minimizer);
    full.unpack(x, poses, global);
    for (auto& pose : poses)
    {
      pose.quaternion.normalize();
    }
    report.descriptionLength = full.descriptionLength(poses, global);
    report.iterations += r.iterations;
    report.evaluations += r.evaluations;
    report.gradientNorm = r.gradientNorm;
    report.stop = r.stop;
    if (r.cancelled)
    {
      result.cancelled = true;
      return result;
    }
  }
  report.seconds = secondsSince(start);
  report.secondsPerEvaluation = report.seconds / std::max(1, report.evaluations);
  result.stages.push_back(report);
  result.states.push_back({"rigid", 0, poses, global});
  done += weights[0];

  // Non-rigid levels (Eq. 3.29), each between two uniformity steps (Eq. 5.13).
  for (int L = 1; L <= settings.levels; ++L)
  {
    start = std::chrono::steady_clock::now();
    const std::string name = "level-" + std::to_string(L);
    progress(done / totalWeight, "correspondence: level " + std::to_string(L));
    const ReparameterizationGrid grid = ReparameterizationGrid::forLevel(L, h);
    const CorrespondenceState& previous = result.states.back();
    std::vector<SubjectPose> levelPoses = previous.poses;
    Eigen::VectorXd levelGlobal;
    const std::optional<ReparameterizationGrid> previousGrid = stateGrid(previous, h);
    for (auto& pose : levelPoses)
    {
      pose.deformation = previousGrid ? previousGrid->refine(pose.deformation)
                                      : Eigen::VectorXd::Zero(grid.parameterCount());
    }
    levelGlobal = previousGrid && previous.global.size()
                      ? previousGrid->refine(previous.global)
                      : Eigen::VectorXd::Zero(grid.parameterCount());
    const LandmarkGrid landmarks = landmarkGrid(settings.landmarks << (2 * (L - 1)), h);
    StageReport level;
    level.name = name;
    level.landmarks = landmarks.count();
    const auto uniformity = [&](bool first)
    {
      UniformityObjective objective(subjects, landmarks, &grid, grid, levelPoses,
                                    settings.uniformityWeight, settings.threads);
      if (first)
      {
        level.meanStretchBefore = objective.meanStretch(levelGlobal);
      }
      if (settings.uniformSampling)
      {
        MinimizerSettings m = minimizer;
        m.maxIterations = std::min(100, settings.maxIterations);
        const MinimizerResult r = minimize(objective, levelGlobal, m);
        level.evaluations += r.evaluations;
        if (r.cancelled)
        {
          result.cancelled = true;
        }
      }
      level.meanStretch = objective.meanStretch(levelGlobal);
    };
    uniformity(true);
    if (result.cancelled)
    {
      return result;
    }
    CorrespondenceObjective objective(
        subjects, landmarks, &grid, &grid, settings,
        CorrespondenceObjective::Rotation | CorrespondenceObjective::Translation |
            CorrespondenceObjective::Angle | CorrespondenceObjective::Deformation);
    objective.setTranslationScale(scale);
    objective.setState(levelPoses, levelGlobal);
    level.descriptionLengthBefore = objective.descriptionLength(levelPoses, levelGlobal);
    Eigen::VectorXd x = objective.pack(levelPoses, levelGlobal);
    MinimizerSettings m = minimizer;
    m.gradientTolerance = settings.gradientTolerance * std::pow(2.0, -L);
    const MinimizerResult r = minimize(std::ref(objective), x, m);
    objective.unpack(x, levelPoses, levelGlobal);
    for (auto& pose : levelPoses)
    {
      pose.quaternion.normalize();
    }
    level.iterations = r.iterations;
    level.evaluations += r.evaluations;
    level.gradientNorm = r.gradientNorm;
    level.stop = r.stop;
    if (r.cancelled)
    {
      result.cancelled = true;
      return result;
    }
    uniformity(false);
    if (result.cancelled)
    {
      return result;
    }
    objective.setState(levelPoses, levelGlobal);
    level.descriptionLength = objective.descriptionLength(levelPoses, levelGlobal);
    const int density = settings.checkDensity;
    level.minimumDeterminant = std::min(objective.minimumDeterminant(levelPoses),
                                        grid.minimumJacobianDeterminant(grid.expand(levelGlobal),
                                                                        density * landmarks.around,
                                                                        density * landmarks.along));
    level.seconds = secondsSince(start);
    level.secondsPerEvaluation = level.seconds / std::max(1, level.evaluations);
    result.stages.push_back(level);
    done += weights[L];
    if (level.minimumDeterminant < settings.minimumDeterminant)
    {
      result.note =
          name + " was undone: its maps reach det J = " + std::to_string(level.minimumDeterminant) +
          " (< " + std::to_string(settings.minimumDeterminant) +
          ") on the fold check grid; the model uses " + result.states.back().stage;
      break;
    }
    result.states.push_back({name, L, levelPoses, levelGlobal});
  }
  progress(1.0, "correspondence: done");
  return result;
}

} // namespace tubular::shape
