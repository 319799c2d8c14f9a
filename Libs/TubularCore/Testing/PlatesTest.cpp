// Plate templates: the fitting errors of errata E14, rigid alignment, k-means over plate counts,
// size clusters, and solid plates.

#include "Core/Errors.h"
#include "Core/Random.h"
#include "Mesh/MeshGeometry.h"
#include "Mesh/MeshTopology.h"
#include "Plates/PlateClustering.h"
#include "Plates/SolidPlate.h"

#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>

using namespace tubular;
using namespace tubular::plates;

namespace
{

// A curved, asymmetric patch of `around` x `along` landmarks, about 12 x 40 mm.
Patch templatePatch(int around = 8, int along = 30)
{
  Patch p(around * along, 3);
  for (int j = 0; j < along; ++j)
  {
    for (int i = 0; i < around; ++i)
    {
      const double x = -6.0 + 12.0 * i / (around - 1), y = -20.0 + 40.0 * j / (along - 1);
      p.row(j * around + i) << x, y, 0.03 * x * x - 0.004 * y * y + 0.0004 * y * y * y / 10.0;
    }
  }
  return p;
}

Eigen::Matrix3d randomRotation(Random& random)
{
  Eigen::Quaterniond q(random.uniform(-1, 1), random.uniform(-1, 1), random.uniform(-1, 1),
                       random.uniform(-1, 1));
  return q.normalized().toRotationMatrix();
}

// Root mean square distance of the landmarks to their centroid: the patch's size.
double size(const Patch& p)
{
  return std::sqrt((p.rowwise() - p.colwise().mean()).squaredNorm() / p.rows());
}

Patch moved(const Patch& p, const Eigen::Matrix3d& R, const Eigen::Vector3d& t)
{
  return (p * R.transpose()).rowwise() + t.transpose();
}

} // namespace

TEST(Plates, FittingErrorsAreUnsquaredQuantilesOfTheDistances)
{
  std::vector<double> d(10);
  std::iota(d.begin(), d.end(), 1.0); // 1 .. 10 mm
  EXPECT_DOUBLE_EQ(quantileDistance(d, 50.0), 5.0);
  EXPECT_DOUBLE_EQ(quantileDistance(d, 90.0), 9.0);
  EXPECT_DOUBLE_EQ(quantileDistance(d, 100.0), 10.0);
  EXPECT_DOUBLE_EQ(quantileDistance(d, 51.0), 6.0); // k = ceil(5.1) = 6
  // All landmarks 2 mm away: E90 = 2 mm (the printed square would give 4).
  EXPECT_DOUBLE_EQ(quantileDistance(std::vector<double>(40, 2.0), 90.0), 2.0);
  // Through a fit: a region whose landmarks sit 0.5 .. 4.5 mm off a flat plate (four of each),
  // along its normal, odd in both plate directions so that no rigid motion brings it closer,
  // then moved rigidly: the fit aligns it and measures 0.5 .. 4.5 mm, unsquared.
  Patch plate(20, 3), roc(20, 3);
  for (int k = 0; k < 10; ++k)
  {
    const double x = 10.0 * k - 45.0, magnitude = std::abs(x) / 10.0; // 0.5 .. 4.5
    for (int side = 0; side < 2; ++side)
    {
      const double y = side ? 2.5 : -2.5;
      plate.row(2 * k + side) << x, y, 0.0;
      roc.row(2 * k + side) << x, y, magnitude * (x > 0 ? 1.0 : -1.0) * (y > 0 ? 1.0 : -1.0);
    }
  }
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Patch moved = (roc * R.transpose()).rowwise() + Eigen::RowVector3d(12, -30, 7);
  const SubjectFit fit = subjectFit(moved, plate);
  EXPECT_NEAR(fit.e50, 2.5, 1e-6); // k = 10 of 20
  EXPECT_NEAR(fit.e90, 4.5, 1e-6); // k = 18
  EXPECT_NEAR(fit.e100, 4.5, 1e-6);
  EXPECT_NEAR(fit.within1mm, 0.2, 1e-12);
  EXPECT_NEAR(fit.within2mm, 0.4, 1e-12);
  const std::vector<double> distances = fitDistances(moved, plate);
  std::vector<double> sorted = distances;
  std::sort(sorted.begin(), sorted.end());
  for (int k = 0; k < 20; ++k)
  {
    EXPECT_NEAR(sorted[k], 0.5 + k / 4, 1e-6) << k;
  }
  // A region identical to its plate, moved: nothing off.
  EXPECT_NEAR(
      subjectFit((plate * R.transpose()).rowwise() + Eigen::RowVector3d(1, 2, 3), plate).e100, 0.0,
      1e-9);
  EXPECT_THROW(quantileDistance({}, 50.0), InvalidInputError);
  EXPECT_THROW(quantileDistance(d, 0.0), InvalidInputError);
}

TEST(Plates, ProcrustesRecoversAKnownMotionAlsoForAnAlmostPlanarPatch)
{
  Random random(3);
  for (const double flatness : {1.0, 1e-7})
  {
    Patch source = templatePatch();
    source.col(2) *= flatness;
    for (int trial = 0; trial < 5; ++trial)
    {
      const Eigen::Matrix3d R = randomRotation(random);
      const Eigen::Vector3d t(random.uniform(-50, 50), random.uniform(-50, 50),
                              random.uniform(-50, 50));
      const RigidMotion m = procrustes(source, moved(source, R, t));
      EXPECT_LT((m.rotation - R).cwiseAbs().maxCoeff(), 1e-9) << "flatness " << flatness;
      EXPECT_LT((m.translation - t).cwiseAbs().maxCoeff(), 1e-9) << "flatness " << flatness;
      EXPECT_NEAR(m.rotation.determinant(), 1.0, 1e-12);
    }
  }
  // A mirror image is not reached by a reflection: the result stays a rotation.
  Patch mirrored = templatePatch();
  mirrored.col(0) = -mirrored.col(0);
  EXPECT_NEAR(procrustes(templatePatch(), mirrored).rotation.determinant(), 1.0, 1e-12);
}

TEST(Plates, OnePlateIsTheMeanAndOnePlatePerSubjectFitsExactly)
{
  Random random(8);
  const Patch base = templatePatch();
  std::vector<Patch> rocs;
  for (int i = 0; i < 9; ++i)
  {
    Patch p = base;
    p.col(2) += 0.5 * random.uniform(-1, 1) * (p.col(1) / 20.0).array().square().matrix();
    p += Patch::NullaryExpr(p.rows(), 3, [&] { return 0.2 * random.gaussian(); });
    rocs.push_back(moved(p, randomRotation(random), Eigen::Vector3d(i, -i, 2 * i)));
  }
  const std::vector<Patch> aligned = alignPatches(rocs, base);
  ClusteringSettings settings;
  settings.maxPlates = 20; // clipped to the 9 subjects
  const std::vector<Clustering> result = clusterPatches(aligned, settings);
  ASSERT_EQ(result.size(), 9u);
  Patch mean = Patch::Zero(base.rows(), 3);
  for (const Patch& p : aligned)
  {
    mean += p / 9.0;
  }
  EXPECT_LT((result[0].centres[0] - mean).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(result[8].objective, 0.0, 1e-20);
  EXPECT_NEAR(result[8].e100, 0.0, 1e-9);
  for (size_t k = 1; k < result.size(); ++k)
  {
    EXPECT_LE(result[k].objective, result[k - 1].objective * (1.0 + 1e-12)) << k + 1 << " plates";
  }
}

TEST(Plates, ObjectiveNeverIncreasesWithThePlateCount)
{
  Random random(21);
  const Patch base = templatePatch(6, 20);
  std::vector<Patch> rocs;
  for (int i = 0; i < 40; ++i)
  {
    Patch p = base * random.uniform(0.85, 1.15);
    p.col(2) += random.uniform(-1, 1) * (p.col(0) / 6.0).array().square().matrix();
    p += Patch::NullaryExpr(p.rows(), 3, [&] { return 0.1 * random.gaussian(); });
    rocs.push_back(p);
  }
  const std::vector<Patch> aligned = alignPatches(rocs, base);
  for (const int restarts : {0, 3})
  {
    ClusteringSettings settings;
    settings.restarts = restarts;
    settings.seed = 5;
    const std::vector<Clustering> result = clusterPatches(aligned, settings);
    ASSERT_EQ(result.size(), 20u);
    for (size_t k = 1; k < result.size(); ++k)
    {
      EXPECT_LE(result[k].objective, result[k - 1].objective)
          << k + 1 << " plates, " << restarts << " restarts";
    }
    // Seeded: the same clusters again.
    EXPECT_EQ(clusterPatches(aligned, settings)[4].cluster, result[4].cluster);
  }
}

TEST(Plates, ThreeSizesComeOutAsThreePlates)
{
  // 3 x 20 regions of contact from one template scaled 0.9, 1.0 and 1.1 (1 % spread), 0.1 mm
  // noise, each moved rigidly.
  Random random(13);
  const Patch base = templatePatch();
  std::vector<Patch> rocs;
  std::vector<int> truth;
  std::vector<double> sizes;
  for (int group = 0; group < 3; ++group)
  {
    for (int i = 0; i < 20; ++i)
    {
      const double scale = (0.9 + 0.1 * group) * (1.0 + 0.01 * random.gaussian());
      Patch p = base * scale;
      p += Patch::NullaryExpr(p.rows(), 3, [&] { return 0.1 * random.gaussian(); });
      p = moved(p, randomRotation(random),
                Eigen::Vector3d(random.uniform(-30, 30), random.uniform(-30, 30), 0.0));
      rocs.push_back(p);
      truth.push_back(group);
      sizes.push_back(size(p));
    }
  }
  const std::vector<Patch> aligned = alignPatches(rocs, base);
  for (size_t i = 0; i < aligned.size(); ++i)
  {
    EXPECT_NEAR(size(aligned[i]), sizes[i], 1e-9) << "the alignment must not scale";
  }
  ClusteringSettings settings;
  settings.maxPlates = 5;
  const std::vector<Clustering> result = clusterPatches(aligned, settings);
  const double ari = adjustedRandIndex(result[2].cluster, truth);
  std::cout << "3 plates: adjusted Rand index " << ari << ", E90 " << result[2].e90
            << " mm (1 plate: " << result[0].e90 << " mm)\n";
  EXPECT_GE(ari, 0.95);
  EXPECT_LE(result[2].e90, 0.5 * result[0].e90);
}

TEST(Plates, AdjustedRandIndexOfKnownLabellings)
{
  EXPECT_DOUBLE_EQ(adjustedRandIndex({0, 0, 1, 1}, {1, 1, 0, 0}), 1.0);
  // The classic example: {a a a b b b} vs {a a b b c c}: ARI = 0.24242...
  EXPECT_NEAR(adjustedRandIndex({0, 0, 0, 1, 1, 1}, {0, 0, 1, 1, 2, 2}), 8.0 / 33.0, 1e-12);
}

TEST(Plates, SolidPlateIsClosedOutwardAndHasTheExpectedVolume)
{
  // A gently curved patch: a 40 x 16 mm piece of a cylinder of radius 60 mm, its triangles
  // facing outward (away from the axis, where the bone is).
  const int around = 17, along = 41;
  TriangleMesh patch;
  patch.V.resize(around * along, 3);
  for (int j = 0; j < along; ++j)
  {
    for (int i = 0; i < around; ++i)
    {
      const double phi = (16.0 / 60.0) * (i / (around - 1.0) - 0.5);
      patch.V.row(j * around + i) << 60.0 * std::cos(phi), 60.0 * std::sin(phi),
          40.0 * j / (along - 1.0);
    }
  }
  patch.F.resize(2 * (around - 1) * (along - 1), 3);
  int f = 0;
  for (int j = 0; j + 1 < along; ++j)
  {
    for (int i = 0; i + 1 < around; ++i)
    {
      const int a = j * around + i, b = a + 1, c = a + around, d = c + 1;
      patch.F.row(f++) << a, b, d;
      patch.F.row(f++) << a, d, c;
    }
  }
  // Outward: the normal of the first face points away from the axis.
  const Eigen::Vector3d n0 = (patch.V.row(patch.F(0, 1)) - patch.V.row(patch.F(0, 0)))
                                 .cross(patch.V.row(patch.F(0, 2)) - patch.V.row(patch.F(0, 0)))
                                 .transpose();
  ASSERT_GT(n0.dot(Eigen::Vector3d(patch.V(0, 0), patch.V(0, 1), 0.0)), 0.0);

  const double thickness = 2.0, gap = 0.5;
  const TriangleMesh solid = solidPlate(patch, gap, thickness);
  const TopologyReport t = analyzeTopology(solid);
  EXPECT_TRUE(t.isClosed());
  EXPECT_TRUE(t.isCleanManifold());
  EXPECT_EQ(t.genus, 0);
  EXPECT_EQ(t.inconsistentlyOrientedEdgeCount, 0);
  const double volume = enclosedVolume(solid), expected = surfaceArea(patch) * thickness;
  std::cout << "solid plate volume " << volume << " mm^3, area x thickness " << expected << "\n";
  EXPECT_GT(volume, 0.0) << "normals must point out of the solid";
  EXPECT_NEAR(volume / expected, 1.0, 0.05);
  // The bone side lies `gap` from the template.
  EXPECT_NEAR(std::hypot(solid.V(0, 0), solid.V(0, 1)), 60.0 + gap, 1e-4);

  EXPECT_THROW(solidPlate(patch, gap, 0.0), InvalidInputError);
  EXPECT_THROW(solidPlate(patch, -1.0, thickness), InvalidInputError);
}

namespace
{

// The exact k-means optimum (every partition of the subjects into k non-empty clusters), its
// objective and E100 (the library's fit: each subject aligned rigidly to its centre).
std::pair<double, double> exactOptimum(const std::vector<Patch>& rocs, int k)
{
  const int n = static_cast<int>(rocs.size());
  std::vector<int> labels(n, 0);
  double bestObjective = std::numeric_limits<double>::infinity(), bestE100 = 0.0;
  // Restricted growth strings enumerate each partition once.
  std::function<void(int, int)> next = [&](int i, int used)
  {
    if (i == n)
    {
      if (used != k)
      {
        return;
      }
      std::vector<Patch> centres(k, Patch::Zero(rocs[0].rows(), 3));
      std::vector<int> sizes(k, 0);
      for (int s = 0; s < n; ++s)
      {
        centres[labels[s]] += rocs[s];
        ++sizes[labels[s]];
      }
      double objective = 0.0, e100 = 0.0;
      for (int c = 0; c < k; ++c)
      {
        centres[c] /= sizes[c];
      }
      for (int s = 0; s < n; ++s)
      {
        objective += (rocs[s] - centres[labels[s]]).squaredNorm();
        e100 += subjectFit(rocs[s], centres[labels[s]]).e100 / n;
      }
      if (objective < bestObjective - 1e-12)
      {
        bestObjective = objective;
        bestE100 = e100;
      }
      return;
    }
    for (int l = 0; l <= std::min(used, k - 1); ++l)
    {
      labels[i] = l;
      next(i + 1, std::max(used, l + 1));
    }
  };
  next(0, 0);
  return {bestObjective / (n * rocs[0].rows()), bestE100};
}

} // namespace

TEST(Plates, TheFittingErrorNeedNotFallWithMorePlates)
{
  // Documentation: 7 subjects whose regions differ from a common flat patch of 15 x 15
  // landmarks (2 mm apart) only by normal offsets at three landmarks far apart. The exact
  // k-means optimum lowers the objective from 2 to 3 plates while E100, the largest distance of
  // a subject's region to its plate averaged over the subjects, rises: more plates fit better
  // on average squared distance, not necessarily at each subject's worst landmark.
  const double offsets[7][3] = {
      {1.277, -0.003, 4.142}, {1.311, 2.811, 4.588},  {2.876, 0.433, 3.387}, {2.808, 1.322, 2.101},
      {2.352, 3.764, 3.677},  {3.322, -1.022, 1.857}, {3.352, 4.852, 2.654}};
  Patch base(225, 3);
  for (int j = 0; j < 15; ++j)
  {
    for (int i = 0; i < 15; ++i)
    {
      base.row(j * 15 + i) << 2.0 * i, 2.0 * j, 0.0;
    }
  }
  const int at[3] = {0 * 15 + 0, 7 * 15 + 14, 14 * 15 + 3};
  std::vector<Patch> rocs;
  for (const auto& o : offsets)
  {
    Patch p = base;
    for (int c = 0; c < 3; ++c)
    {
      p(at[c], 2) += o[c];
    }
    rocs.push_back(p);
  }
  const auto [objective2, e100two] = exactOptimum(rocs, 2);
  const auto [objective3, e100three] = exactOptimum(rocs, 3);
  std::cout << "exact optimum: objective " << objective2 << " -> " << objective3 << " mm^2, E100 "
            << e100two << " -> " << e100three << " mm\n";
  EXPECT_LT(objective3, objective2);
  EXPECT_GT(e100three, e100two);
  // The clustering finds these optima.
  ClusteringSettings settings;
  settings.maxPlates = 3;
  settings.restarts = 20;
  const std::vector<Clustering> result = clusterPatches(rocs, settings);
  EXPECT_NEAR(result[1].objective, objective2, 1e-12);
  EXPECT_NEAR(result[2].objective, objective3, 1e-12);
  EXPECT_GT(result[2].e100, result[1].e100);
}

TEST(Plates, LeaveOneOutFitsEachSubjectToPlatesDesignedWithoutIt)
{
  // Three copies of one shape and four of a bent one. With one plate, a subject left out is
  // fitted to the mean of the six others: (2A + 4B) / 6 for an A, (3A + 3B) / 6 for a B, worse
  // than the in-sample mean (3A + 4B) / 7. With two plates the six others still hold both
  // shapes, so each subject finds its own shape again: no error. (The design's partition is held;
  // here it is the two shapes, which clustering the others afresh would find too.)
  const Patch a = templatePatch();
  Patch bend = Patch::Zero(a.rows(), 3);
  bend.col(2) = 2.0 * (a.col(1) / 20.0).array().square().matrix();
  const Patch b = a + bend;
  const std::vector<Patch> aligned = {b, a, b, a, b, b, a};
  ClusteringSettings settings;
  settings.maxPlates = 20; // clipped to the 7 subjects
  const std::vector<Clustering> inSample = clusterPatches(aligned, settings);
  const std::vector<LeaveOneOutFit> loo = leaveOneOutFits(aligned, inSample);
  ASSERT_EQ(loo.size(), 6u); // 1 .. 6 plates: seven plates leave a subject without its own
  const SubjectFit fitA = subjectFit(a, a + (4.0 / 6.0) * bend);
  const SubjectFit fitB = subjectFit(b, a + 0.5 * bend);
  EXPECT_NEAR(loo[0].e90, (3.0 * fitA.e90 + 4.0 * fitB.e90) / 7.0, 1e-9);
  EXPECT_NEAR(loo[0].e100, (3.0 * fitA.e100 + 4.0 * fitB.e100) / 7.0, 1e-9);
  EXPECT_GT(loo[0].e90, inSample[0].e90 * 1.1);
  for (std::size_t k = 1; k < loo.size(); ++k)
  {
    EXPECT_EQ(loo[k].plates, static_cast<int>(k) + 1);
    EXPECT_LT(loo[k].e100, 1e-9) << loo[k].plates << " plates";
  }
  EXPECT_THROW(leaveOneOutFits({a}, clusterPatches({a}, settings)), InvalidInputError);
}
