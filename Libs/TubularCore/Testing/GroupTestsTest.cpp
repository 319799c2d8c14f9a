// Group differences per landmark: Hotelling T² (Eqs. 5.19, 5.24), permutation p-values (errata
// E12), Benjamini-Hochberg (Eq. 5.26, errata E13): identities, invariance, calibration under the
// null, and power.

#include "Statistics/GroupTests.h"
#include "Core/Errors.h"
#include "Core/Random.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include <cmath>

using namespace tubular;
using namespace tubular::stats;

namespace
{

LandmarkSet noise(Random& random, int np, double sd)
{
  return LandmarkSet::NullaryExpr(np, 3, [&] { return sd * random.gaussian(); });
}

std::vector<char> firstAreX(int nx, int ny)
{
  std::vector<char> labels(nx + ny, 0);
  std::fill(labels.begin(), labels.begin() + nx, 1);
  return labels;
}

// A straight tube of `length` mm on a ring x row landmark grid, centred at its middle.
LandmarkSet tube(double length, double radius, int around = 12, int along = 20)
{
  LandmarkSet p(around * along, 3);
  for (int j = 0; j < along; ++j)
  {
    for (int i = 0; i < around; ++i)
    {
      const double theta = 2.0 * M_PI * i / around, t = static_cast<double>(j) / (along - 1);
      p.row(j * around + i) << radius * std::cos(theta), radius * std::sin(theta),
          (t - 0.5) * length;
    }
  }
  return p;
}

double significantFraction(const GroupTest& test)
{
  const FalseDiscoveryRate fdr = benjaminiHochberg(test.p, 0.05);
  return static_cast<double>(fdr.discoveries) / test.p.size();
}

} // namespace

TEST(GroupTests, HotellingMatchesThePooledFormWhenGroupsAreEqualAndIsRigidlyInvariant)
{
  Random random(1);
  const int n = 6, np = 5;
  std::vector<LandmarkSet> subjects;
  for (int i = 0; i < 2 * n; ++i)
  {
    LandmarkSet p = noise(random, np, 1.0);
    if (i < n)
    {
      p.col(0).array() += 0.8;
    }
    subjects.push_back(p);
  }
  const std::vector<char> labels = firstAreX(n, n);
  const Eigen::VectorXd t = hotellingUnpaired(subjects, labels);
  for (int k = 0; k < np; ++k)
  {
    // n_x = n_y: t = n_x n_y / (n_x + n_y) d^T S_p^-1 d with the pooled covariance.
    Eigen::Vector3d mx = Eigen::Vector3d::Zero(), my = Eigen::Vector3d::Zero();
    for (int i = 0; i < 2 * n; ++i)
    {
      (i < n ? mx : my) += subjects[i].row(k).transpose() / n;
    }
    Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
    for (int i = 0; i < 2 * n; ++i)
    {
      const Eigen::Vector3d d = subjects[i].row(k).transpose() - (i < n ? mx : my);
      S += d * d.transpose();
    }
    S /= (2.0 * n - 2.0);
    const Eigen::Vector3d d = mx - my;
    const double pooled = n * n / (2.0 * n) * d.dot(S.ldlt().solve(d));
    EXPECT_NEAR(t(k), pooled, 1e-10 * pooled) << "landmark " << k;
  }
  // A common rigid motion changes neither statistic.
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::RowVector3d shift(40, -20, 100);
  std::vector<LandmarkSet> moved;
  for (const LandmarkSet& s : subjects)
  {
    moved.push_back((s * R.transpose()).rowwise() + shift);
  }
  EXPECT_LT((hotellingUnpaired(moved, labels) - t).cwiseAbs().maxCoeff(), 1e-8 * t.maxCoeff());
  std::vector<LandmarkSet> x(subjects.begin(), subjects.begin() + n),
      y(subjects.begin() + n, subjects.end()), xm(moved.begin(), moved.begin() + n),
      ym(moved.begin() + n, moved.end());
  PermutationSettings few;
  few.permutations = 10;
  const GroupTest paired = pairedTest(x, y, few), pairedMoved = pairedTest(xm, ym, few);
  EXPECT_LT((paired.statistic - pairedMoved.statistic).cwiseAbs().maxCoeff(),
            1e-8 * paired.statistic.maxCoeff());
  EXPECT_THROW(hotellingUnpaired(std::vector<LandmarkSet>(subjects.begin(), subjects.begin() + 4),
                                 {1, 1, 0, 0}),
               InvalidInputError); // n_x + n_y >= 5 (errata E19)
}

TEST(GroupTests, FourAgainstFourIsEnumeratedExactly)
{
  Random random(2);
  std::vector<LandmarkSet> subjects;
  for (int i = 0; i < 8; ++i)
  {
    LandmarkSet p = noise(random, 30, 1.0);
    if (i < 4)
    {
      p.col(1).array() += 1.5;
    }
    subjects.push_back(p);
  }
  PermutationSettings settings;
  settings.permutations = 10000;
  const GroupTest test = unpairedTest(subjects, firstAreX(4, 4), settings);
  EXPECT_TRUE(test.exact);
  EXPECT_EQ(test.labellings, 70);
  for (Eigen::Index k = 0; k < test.p.size(); ++k)
  {
    const double count = test.p(k) * 70.0;
    EXPECT_NEAR(count, std::round(count), 1e-9) << "p is a multiple of 1/70";
    EXPECT_GE(test.p(k), 2.0 / 70.0 - 1e-12); // the labelling and its swap
  }
  // Paired with 5 pairs: 2^4 = 16 distinct sign patterns.
  std::vector<LandmarkSet> x(subjects.begin(), subjects.begin() + 5), y;
  for (int i = 0; i < 5; ++i)
  {
    y.push_back(noise(random, 30, 1.0));
  }
  const GroupTest paired = pairedTest(x, y, settings);
  EXPECT_TRUE(paired.exact);
  EXPECT_EQ(paired.labellings, 16);
  for (Eigen::Index k = 0; k < paired.p.size(); ++k)
  {
    EXPECT_NEAR(paired.p(k) * 16.0, std::round(paired.p(k) * 16.0), 1e-9);
  }
}

TEST(GroupTests, OneLandmarkUnderTheNullIsCalibrated)
{
  Random random(3);
  PermutationSettings settings;
  settings.permutations = 199;
  settings.threads = 1;
  int small = 0;
  const int sets = 2000;
  for (int s = 0; s < sets; ++s)
  {
    std::vector<LandmarkSet> subjects;
    for (int i = 0; i < 20; ++i)
    {
      subjects.push_back(noise(random, 1, 1.0));
    }
    settings.seed = 1000 + s;
    const GroupTest test = unpairedTest(subjects, firstAreX(10, 10), settings);
    EXPECT_GT(test.p(0), 0.0);
    small += test.p(0) <= 0.05;
  }
  const double rate = static_cast<double>(small) / sets;
  std::cout << "P(p <= 0.05) under the null: " << rate << "\n";
  EXPECT_GE(rate, 0.035);
  EXPECT_LE(rate, 0.065);
}

TEST(GroupTests, GlobalNullSeldomGivesADiscovery)
{
  Random random(4);
  PermutationSettings settings;
  settings.permutations = 999;
  int withDiscovery = 0;
  const int sets = 100;
  for (int s = 0; s < sets; ++s)
  {
    std::vector<LandmarkSet> subjects;
    for (int i = 0; i < 20; ++i)
    {
      subjects.push_back(noise(random, 400, 1.0));
    }
    settings.seed = 77 + s;
    const GroupTest test = unpairedTest(subjects, firstAreX(10, 10), settings);
    withDiscovery += benjaminiHochberg(test.p, 0.05).discoveries > 0;
  }
  const double rate = static_cast<double>(withDiscovery) / sets;
  std::cout << "null data sets with any discovery: " << rate << " (the printed p-value: ~0.29)\n";
  EXPECT_LE(rate, 0.10);
}

TEST(GroupTests, BenjaminiHochbergByHand)
{
  // n = 10, alpha = 0.05: thresholds 0.005, 0.010, ..., 0.050.
  Eigen::VectorXd p(10);
  p << 0.001, 0.008, 0.039, 0.041, 0.042, 0.060, 0.074, 0.205, 0.212, 0.216;
  FalseDiscoveryRate r = benjaminiHochberg(p, 0.05);
  // p_(2) = 0.008 <= 0.010; p_(3) = 0.039 > 0.015; p_(5) = 0.042 > 0.025: i_FDR = 2.
  EXPECT_EQ(r.discoveries, 2);
  EXPECT_EQ(r.significant, std::vector<char>({1, 1, 0, 0, 0, 0, 0, 0, 0, 0}));
  EXPECT_DOUBLE_EQ(r.threshold, 0.008);
  // q_(i) = min_{j >= i} n p_(j) / j.
  EXPECT_NEAR(r.q(0), 0.01, 1e-12);           // min(0.01, 0.04, ...)
  EXPECT_NEAR(r.q(1), 0.04, 1e-12);           // 10 * 0.008 / 2
  EXPECT_NEAR(r.q(2), 10 * 0.042 / 5, 1e-12); // min over j >= 3 is at j = 5
  EXPECT_NEAR(r.q(9), 0.216, 1e-12);
  // Ties at the threshold are all significant.
  Eigen::VectorXd tied(4);
  tied << 0.02, 0.0125, 0.0125, 0.9;
  r = benjaminiHochberg(tied, 0.05);
  // thresholds 0.0125, 0.025, 0.0375, 0.05: i_FDR = 3 (p_(3) = 0.02 <= 0.0375).
  EXPECT_EQ(r.discoveries, 3);
  EXPECT_EQ(r.significant, std::vector<char>({1, 1, 1, 0}));
  // No discovery: i_FDR = 0 declares nothing significant.
  Eigen::VectorXd none(3);
  none << 0.2, 0.5, 0.9;
  r = benjaminiHochberg(none, 0.05);
  EXPECT_EQ(r.discoveries, 0);
  EXPECT_DOUBLE_EQ(r.threshold, 0.0);
  EXPECT_EQ(r.significant, std::vector<char>(3, 0));
}

TEST(GroupTests, PowerUnpairedAndPaired)
{
  Random random(5);
  // Unpaired: tubes 100 vs 110 mm long, 3 % spread, 10 vs 10.
  std::vector<LandmarkSet> subjects;
  for (int i = 0; i < 20; ++i)
  {
    const double length = (i < 10 ? 100.0 : 110.0) * (1.0 + 0.03 * random.gaussian());
    subjects.push_back(tube(length, 5.0) + noise(random, 240, 0.05));
  }
  PermutationSettings settings;
  settings.permutations = 2000;
  const double unpaired = significantFraction(unpairedTest(subjects, firstAreX(10, 10), settings));
  std::cout << "unpaired, 100 vs 110 mm: " << unpaired << " of the landmarks significant\n";
  EXPECT_GE(unpaired, 0.85);
  // Paired: 15 pairs, 8 % spread between subjects, the right one 2 % longer.
  std::vector<LandmarkSet> right, left, both;
  for (int i = 0; i < 15; ++i)
  {
    const double length = 100.0 * (1.0 + 0.08 * random.gaussian());
    right.push_back(tube(1.02 * length, 5.0) + noise(random, 240, 0.05));
    left.push_back(tube(length, 5.0) + noise(random, 240, 0.05));
  }
  const double paired = significantFraction(pairedTest(right, left, settings));
  both = right;
  both.insert(both.end(), left.begin(), left.end());
  const double ignoringPairs = significantFraction(unpairedTest(both, firstAreX(15, 15), settings));
  std::cout << "paired, right 2 % longer: " << paired << "; unpaired on the same data "
            << ignoringPairs << "\n";
  EXPECT_GE(paired, 0.60);
  EXPECT_LE(ignoringPairs, 0.05);
}

TEST(GroupTests, SeededRunsRepeat)
{
  Random random(6);
  std::vector<LandmarkSet> subjects;
  for (int i = 0; i < 16; ++i)
  {
    subjects.push_back(noise(random, 50, 1.0));
  }
  PermutationSettings a;
  a.permutations = 500;
  a.seed = 9;
  PermutationSettings b = a;
  b.threads = 1;
  EXPECT_EQ(unpairedTest(subjects, firstAreX(8, 8), a).p,
            unpairedTest(subjects, firstAreX(8, 8), b).p);
}

TEST(GroupTests, FourAgainstSevenIsTheWelchFormByHandAndExactlyEnumerated)
{
  // Landmark 0: group X = (1,0,1), (-1,0,1), (0,1,-1), (0,-1,-1): mean 0, covariance
  // diag(2/3, 2/3, 4/3); group Y = (2,0,0) + (+-1,0,0), (0,+-1,0), (0,0,+-1), 0: mean (2,0,0),
  // covariance diag(1/3, 1/3, 1/3). Welch: M = Cx / 4 + Cy / 7 = diag(3/14, 3/14, 8/21),
  // d = (-2, 0, 0), T^2 = 4 / (3/14) = 56/3. (Pooled: 252/11; n_x and n_y swapped: 112/5.)
  // Landmark 1: every X at 0, every Y at (1, 1, 1): no variance within the groups, but a
  // difference: T^2 = infinity, and only the true labelling reaches it.
  const std::vector<Eigen::RowVector3d> x = {{1, 0, 1}, {-1, 0, 1}, {0, 1, -1}, {0, -1, -1}};
  const std::vector<Eigen::RowVector3d> y = {{3, 0, 0}, {1, 0, 0},  {2, 1, 0}, {2, -1, 0},
                                             {2, 0, 1}, {2, 0, -1}, {2, 0, 0}};
  std::vector<LandmarkSet> subjects;
  for (const auto& p : x)
  {
    LandmarkSet s(2, 3);
    s.row(0) = p;
    s.row(1).setZero();
    subjects.push_back(s);
  }
  for (const auto& p : y)
  {
    LandmarkSet s(2, 3);
    s.row(0) = p;
    s.row(1).setConstant(1.0);
    subjects.push_back(s);
  }
  const std::vector<char> inX = firstAreX(4, 7);
  const Eigen::VectorXd t = hotellingUnpaired(subjects, inX);
  EXPECT_NEAR(t(0), 56.0 / 3.0, 1e-12);
  EXPECT_TRUE(std::isinf(t(1)) && t(1) > 0.0) << t(1);
  PermutationSettings settings;
  settings.permutations = 1000; // C(11, 4) = 330 labellings: enumerated
  const GroupTest test = unpairedTest(subjects, inX, settings);
  ASSERT_TRUE(test.exact);
  EXPECT_EQ(test.labellings, 330);
  // Landmark 0: p = #{labellings with T^2 >= 56/3} / 330, counted here independently.
  int reaching = 0;
  std::vector<char> pick(11, 0);
  std::fill(pick.begin(), pick.begin() + 4, 1);
  std::sort(pick.begin(), pick.end());
  do
  {
    Eigen::Vector3d mx = Eigen::Vector3d::Zero(), my = Eigen::Vector3d::Zero();
    for (int i = 0; i < 11; ++i)
    {
      (pick[i] ? mx : my) += subjects[i].row(0).transpose() / (pick[i] ? 4.0 : 7.0);
    }
    Eigen::Matrix3d cx = Eigen::Matrix3d::Zero(), cy = Eigen::Matrix3d::Zero();
    for (int i = 0; i < 11; ++i)
    {
      const Eigen::Vector3d d = subjects[i].row(0).transpose() - (pick[i] ? mx : my);
      (pick[i] ? cx : cy) += d * d.transpose() / (pick[i] ? 3.0 : 6.0);
    }
    const Eigen::Matrix3d M = cx / 4.0 + cy / 7.0;
    const double value = (mx - my).dot(M.ldlt().solve(mx - my));
    reaching += value >= 56.0 / 3.0 - 1e-9;
  } while (std::next_permutation(pick.begin(), pick.end()));
  EXPECT_NEAR(test.p(0), reaching / 330.0, 1e-12) << reaching << " labellings reach it";
  EXPECT_NEAR(test.p(1), 1.0 / 330.0, 1e-12);
}

TEST(GroupTests, CovariateRegressionGivesTheSlopeAndFindsOnlyTheLandmarkThatFollows)
{
  // Seven subjects, covariate values unevenly spaced. Landmark 0 moves 2 mm per unit along x
  // and 0.5 mm per unit along z: slope (2, 0, 0.5), R^2 = 1, and no permutation but the
  // identity reaches it. Landmark 1 varies by a pattern orthogonal to the covariate: slope 0,
  // R^2 = 0, which every permutation reaches (p = 1). Landmark 2 is the slope of 1 plus noise
  // on y; its slope and R^2 by hand.
  const Eigen::VectorXd x = (Eigen::VectorXd(7) << 0.5, 1.5, 2.0, 4.0, 6.5, 7.0, 9.5).finished();
  const Eigen::VectorXd xc = x.array() - x.mean();
  Eigen::VectorXd c = (Eigen::VectorXd(7) << 3, -1, 4, 1, -5, 9, 2).finished();
  c.array() -= c.mean();
  c -= xc * (xc.dot(c) / xc.squaredNorm());
  const Eigen::VectorXd noise =
      (Eigen::VectorXd(7) << 0.3, -0.2, 0.1, 0.4, -0.5, 0.2, -0.3).finished();
  std::vector<LandmarkSet> subjects;
  for (int i = 0; i < 7; ++i)
  {
    LandmarkSet s(3, 3);
    s.row(0) << 10.0 + 2.0 * x(i), -3.0, 1.0 + 0.5 * x(i);
    s.row(1) << 1.0, 5.0 + c(i), 0.0;
    s.row(2) << 0.0, x(i) + noise(i), 2.0;
    subjects.push_back(s);
  }
  PermutationSettings settings;
  settings.permutations = 999;
  const CovariateTest test = covariateTest(subjects, x, settings);
  EXPECT_NEAR(test.slope(0, 0), 2.0, 1e-12);
  EXPECT_NEAR(test.slope(0, 1), 0.0, 1e-12);
  EXPECT_NEAR(test.slope(0, 2), 0.5, 1e-12);
  EXPECT_NEAR(test.rSquared(0), 1.0, 1e-12);
  EXPECT_LT(test.p(0), 0.01);
  EXPECT_NEAR(test.slope.row(1).norm(), 0.0, 1e-12);
  EXPECT_NEAR(test.rSquared(1), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(test.p(1), 1.0);
  // Landmark 2 by hand: b = sum xc (y - mean y) / sum xc^2, R^2 = b^2 sum xc^2 / sum (y - mean)^2.
  const Eigen::VectorXd y = x + noise;
  const Eigen::VectorXd yc = y.array() - y.mean();
  const double b = xc.dot(yc) / xc.squaredNorm();
  EXPECT_NEAR(test.slope(2, 1), b, 1e-12);
  EXPECT_NEAR(test.rSquared(2), b * b * xc.squaredNorm() / yc.squaredNorm(), 1e-12);
  EXPECT_EQ(test.permutations, 999);
  // Refusals: too few subjects, a constant covariate.
  EXPECT_THROW(covariateTest({subjects.begin(), subjects.begin() + 4}, x.head(4), settings),
               InvalidInputError);
  EXPECT_THROW(covariateTest(subjects, Eigen::VectorXd::Constant(7, 3.0), settings),
               InvalidInputError);
}
