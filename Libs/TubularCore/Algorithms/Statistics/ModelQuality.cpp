#include "Statistics/ModelQuality.h"

#include "Core/Errors.h"
#include "Core/Parallel.h"
#include "Core/Random.h"
#include "Mesh/TriangleTree.h"
#include "Shape/Procrustes.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>

namespace tubular::stats
{

namespace
{

using Points = Eigen::Matrix<double, Eigen::Dynamic, 3>;

struct Pca
{
  Eigen::VectorXd mean;      // 3 n_p
  Eigen::MatrixXd modes;     // 3 n_p x r, orthonormal columns
  Eigen::VectorXd variances; // r, descending
};

Eigen::VectorXd stacked(const Points& p)
{
  const Eigen::MatrixXd t = p.transpose();
  return Eigen::Map<const Eigen::VectorXd>(t.data(), t.size());
}

Points unstacked(const Eigen::VectorXd& v)
{
  return Eigen::Map<const Eigen::Matrix<double, 3, Eigen::Dynamic>>(v.data(), 3, v.size() / 3)
      .transpose();
}

// The PCA of the given subjects through their Gram matrix (n_s is small, 3 n_p large).
Pca pca(const std::vector<Points>& subjects, int leaveOut = -1)
{
  std::vector<int> use;
  for (int i = 0; i < static_cast<int>(subjects.size()); ++i)
  {
    if (i != leaveOut)
    {
      use.push_back(i);
    }
  }
  const int n = static_cast<int>(use.size());
  Eigen::MatrixXd X(3 * subjects.front().rows(), n);
  for (int c = 0; c < n; ++c)
  {
    X.col(c) = stacked(subjects[use[c]]);
  }
  Pca result;
  result.mean = X.rowwise().mean();
  X.colwise() -= result.mean;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(X.transpose() * X);
  const Eigen::VectorXd mu = eig.eigenvalues().reverse();
  const Eigen::MatrixXd V = eig.eigenvectors().rowwise().reverse();
  int r = 0;
  while (r < n - 1 && mu(r) > 1e-12 * std::max(mu(0), 1e-300))
  {
    ++r;
  }
  result.modes.resize(X.rows(), r);
  result.variances.resize(r);
  for (int j = 0; j < r; ++j)
  {
    result.modes.col(j) = X * V.col(j) / std::sqrt(mu(j));
    result.variances(j) = mu(j) / (n - 1);
  }
  return result;
}

TriangleMesh meshOf(const Points& points, const Faces& faces)
{
  TriangleMesh m;
  m.V = points;
  m.F = faces;
  return m;
}

Eigen::VectorXd vertexAreas(const TriangleMesh& mesh)
{
  Eigen::VectorXd area = Eigen::VectorXd::Zero(mesh.vertexCount());
  for (int f = 0; f < mesh.faceCount(); ++f)
  {
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)),
                          c = mesh.V.row(mesh.F(f, 2));
    const double third = 0.5 * (b - a).cross(c - a).norm() / 3.0;
    for (int k = 0; k < 3; ++k)
    {
      area(mesh.F(f, k)) += third;
    }
  }
  return area;
}

double meanDistanceToTree(const TriangleMesh& from, const TriangleTree& to)
{
  const Eigen::VectorXd area = vertexAreas(from);
  double sum = 0.0;
  for (int v = 0; v < from.vertexCount(); ++v)
  {
    sum += area(v) * to.closestPoint(from.V.row(v).transpose()).distance;
  }
  return area.sum() > 0.0 ? sum / area.sum() : 0.0;
}

// The model of `m` modes fitted to a surface (errata E23): closest points from the instance to
// the surface, the instance's pose to them (Procrustes), its coefficients from them in the model's
// frame, until the mean squared distance stops falling (or `iterations`); the pose is always
// the one fitted to the instance it is returned with. Then the area-weighted mean distance from
// the surface to the fitted instance.
double fitDistance(const Pca& model, int m, const TriangleMesh& surface, const TriangleTree& tree,
                   const Faces& faces, int iterations)
{
  const Eigen::MatrixXd P = model.modes.leftCols(m);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(m);
  shape::RigidMotion tau;
  Points instance = unstacked(model.mean);
  double previous = std::numeric_limits<double>::infinity();
  for (int it = 0; it < iterations; ++it)
  {
    instance = unstacked(model.mean + P * b);
    const Points moved = tau.apply(instance);
    Points y(moved.rows(), 3);
    for (Eigen::Index k = 0; k < moved.rows(); ++k)
    {
      y.row(k) = tree.closestPoint(moved.row(k).transpose()).point.transpose();
    }
    tau = shape::procrustes(instance, y);
    const double error =
        (tau.apply(instance) - y).squaredNorm() / std::max<Eigen::Index>(1, y.rows());
    if (std::abs(previous - error) <= 1e-6 * std::max(error, 1e-12))
    {
      break;
    }
    previous = error;
    // z = tau^-1(y) in the model's frame, projected on the modes.
    const Points z = (y.rowwise() - tau.translation.transpose()) * tau.rotation;
    b = P.transpose() * (stacked(z) - model.mean);
  }
  const TriangleMesh fitted = meshOf(tau.apply(instance), faces);
  const TriangleTree fittedTree(fitted.V, fitted.F);
  return meanDistanceToTree(surface, fittedTree);
}

void meanAndError(const std::vector<double>& values, double& mean, double& error)
{
  const double n = static_cast<double>(values.size());
  mean = 0.0;
  for (double v : values)
  {
    mean += v / n;
  }
  double var = 0.0;
  for (double v : values)
  {
    var += (v - mean) * (v - mean);
  }
  error = n > 1 ? std::sqrt(var / (n - 1.0) / n) : 0.0;
}

} // namespace

double meanSurfaceDistance(const TriangleMesh& from, const TriangleMesh& to)
{
  const TriangleTree tree(to.V, to.F);
  return meanDistanceToTree(from, tree);
}

std::vector<QualityRow> modelQuality(const QualityInput& input, const QualitySettings& settings)
{
  const int ns = static_cast<int>(input.landmarks.size());
  if (ns < 3 || static_cast<int>(input.surfaces.size()) != ns)
  {
    throw InvalidInputError("model quality needs at least 3 subjects, each with its surface");
  }
  for (const Points& p : input.landmarks)
  {
    if (p.rows() != input.landmarks.front().rows())
    {
      throw InvalidInputError("model quality: the subjects have different landmark counts");
    }
  }
  const auto checkGoing = [&]()
  {
    if (settings.keepGoing && !settings.keepGoing())
    {
      throw CancelledError("the model quality was cancelled");
    }
  };
  const auto say = [&](double f, const std::string& stage)
  {
    if (settings.progress)
    {
      settings.progress(f, stage);
    }
  };
  const Pca full = pca(input.landmarks);
  const int available = static_cast<int>(full.variances.size());
  int M = settings.maxModes;
  if (M <= 0)
  {
    const double total = full.variances.sum();
    double cumulative = 0.0;
    M = 0;
    while (M < available && cumulative < 0.99 * total)
    {
      cumulative += full.variances(M++);
    }
  }
  // Leave-one-out models have n_s - 2 modes at most.
  M = std::max(1, std::min({M, available, ns - 2}));
  const double np = static_cast<double>(input.landmarks.front().rows());
  std::vector<QualityRow> rows(M);
  for (int m = 1; m <= M; ++m)
  {
    QualityRow& r = rows[m - 1];
    r.modes = m;
    const double c = full.variances.head(m).sum();
    r.compactness = c / np;
    r.compactnessSe = std::sqrt(2.0 / ns) * c / np;
    r.compactnessFraction = c / full.variances.sum();
  }
  std::vector<std::unique_ptr<TriangleTree>> trees(ns);
  for (int i = 0; i < ns; ++i)
  {
    trees[i] = std::make_unique<TriangleTree>(input.surfaces[i].V, input.surfaces[i].F);
  }
  // Reconstruction and generalization: per subject, every m.
  say(0.0, "model quality: reconstruction and generalization");
  std::vector<std::vector<double>> recon(M, std::vector<double>(ns)),
      general(M, std::vector<double>(ns));
  parallelFor(ns, settings.threads,
              [&](int i)
              {
                checkGoing();
                const Pca others = pca(input.landmarks, i);
                for (int m = 1; m <= M; ++m)
                {
                  recon[m - 1][i] = fitDistance(full, m, input.surfaces[i], *trees[i], input.faces,
                                                settings.fitIterations);
                  general[m - 1][i] = fitDistance(
                      others, std::min<int>(m, static_cast<int>(others.variances.size())),
                      input.surfaces[i], *trees[i], input.faces, settings.fitIterations);
                }
              });
  for (int m = 0; m < M; ++m)
  {
    meanAndError(recon[m], rows[m].reconstruction, rows[m].reconstructionSe);
    meanAndError(general[m], rows[m].generalization, rows[m].generalizationSe);
  }
  // Specificity: n_t random instances (the same draws for every m), each against the nearest
  // subject (from the instance's surface to the subject's).
  say(0.6, "model quality: specificity");
  Random random(settings.seed);
  Eigen::MatrixXd draws(settings.samples, M);
  for (Eigen::Index s = 0; s < draws.rows(); ++s)
  {
    for (int j = 0; j < M; ++j)
    {
      draws(s, j) = random.gaussian();
    }
  }
  std::vector<std::vector<double>> specific(M, std::vector<double>(settings.samples));
  constexpr int kCandidates = 10;
  Eigen::MatrixXd stackedSubjects(3 * input.landmarks.front().rows(), ns);
  for (int i = 0; i < ns; ++i)
  {
    stackedSubjects.col(i) = stacked(input.landmarks[i]);
  }
  parallelFor(settings.samples, settings.threads,
              [&](int s)
              {
                checkGoing();
                for (int m = 1; m <= M; ++m)
                {
                  Eigen::VectorXd b(m);
                  for (int j = 0; j < m; ++j)
                  {
                    b(j) = std::sqrt(full.variances(j)) * draws(s, j);
                  }
                  const Eigen::VectorXd y = full.mean + full.modes.leftCols(m) * b;
                  const TriangleMesh instance = meshOf(unstacked(y), input.faces);
                  // The nearest subject by surface distance, looked for among the subjects
                  // nearest by landmark distance (the surface distance follows it closely; the
                  // full search over every subject costs n_s / kCandidates times more).
                  std::vector<std::pair<double, int>> byLandmarks(ns);
                  for (int i = 0; i < ns; ++i)
                  {
                    byLandmarks[i] = {(stackedSubjects.col(i) - y).squaredNorm(), i};
                  }
                  const int candidates = std::min(ns, kCandidates);
                  std::partial_sort(byLandmarks.begin(), byLandmarks.begin() + candidates,
                                    byLandmarks.end());
                  double nearest = std::numeric_limits<double>::infinity();
                  for (int c = 0; c < candidates; ++c)
                  {
                    nearest = std::min(nearest,
                                       meanDistanceToTree(instance, *trees[byLandmarks[c].second]));
                  }
                  specific[m - 1][s] = nearest;
                }
              });
  for (int m = 0; m < M; ++m)
  {
    meanAndError(specific[m], rows[m].specificity, rows[m].specificitySe);
  }
  say(1.0, "model quality: done");
  return rows;
}

} // namespace tubular::stats
