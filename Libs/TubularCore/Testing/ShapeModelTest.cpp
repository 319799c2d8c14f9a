// Description length, its gradient and the point distribution model (thesis §3.4; errata E1-E3),
// and the gradients of the correspondence objectives (Eqs. 3.27, 3.29, 5.13; errata E8, E10, E11).

#include "Shape/ShapeModel.h"
#include "Core/Random.h"
#include "Parameterization/CylindricalMap.h"
#include "Shape/Correspondence.h"
#include "Shape/RigidTransform.h"
#include "Spline/CylindricalSurface.h"

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <cmath>

using namespace tubular;
using namespace tubular::shape;

namespace
{

Eigen::MatrixXd randomMatrix(int rows, int cols, std::uint64_t seed)
{
  Random random(seed);
  Eigen::MatrixXd X(rows, cols);
  for (int i = 0; i < rows; ++i)
  {
    for (int j = 0; j < cols; ++j)
    {
      // Rows of different scales, so that the eigenvalues spread.
      X(i, j) = random.uniform(-1.0, 1.0) * (1.0 + i % 5);
    }
  }
  return X;
}

} // namespace

TEST(DescriptionLength, GradientEqualsCentralDifferences)
{
  // Errata E1's check: a random 21 x 6 landmark matrix, the cut-off between two eigenvalues.
  const Eigen::MatrixXd X = randomMatrix(21, 6, 17);
  const Eigen::VectorXd perLandmark = modeVariances(X) / 7.0;
  const double cutoff = std::sqrt(perLandmark(1) * perLandmark(2));
  Eigen::MatrixXd gradient;
  const DescriptionLength dl = descriptionLength(X, cutoff, &gradient);
  EXPECT_EQ(dl.modesAboveCutoff, 2);
  const double step = 1e-6;
  double worst = 0.0;
  for (Eigen::Index i = 0; i < X.size(); ++i)
  {
    Eigen::MatrixXd plus = X, minus = X;
    plus(i) += step;
    minus(i) -= step;
    const double fd =
        (descriptionLength(plus, cutoff).value - descriptionLength(minus, cutoff).value) /
        (2 * step);
    worst = std::max(worst, std::abs(fd - gradient(i)) / gradient.cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-6);
  // Natural logarithm: mu and its derivative are continuous at the cut-off.
  const double at = perLandmark(2);
  const double below = descriptionLength(X, at * (1 + 1e-10)).value;
  const double above = descriptionLength(X, at * (1 - 1e-10)).value;
  EXPECT_NEAR(below, above, 1e-8);
}

TEST(DescriptionLength, IsScaleFreeInTheLandmarkCount)
{
  // Errata E2: the same population sampled with 4x the landmarks keeps its mu (lambda / n_p).
  Random random(3);
  const int ns = 12;
  Eigen::MatrixXd coefficients(2, ns);
  for (int s = 0; s < ns; ++s)
  {
    coefficients(0, s) = random.uniform(-2, 2);
    coefficients(1, s) = random.uniform(-1, 1);
  }
  const auto sampled = [&](int np)
  {
    Eigen::MatrixXd X(3 * np, ns);
    for (int k = 0; k < np; ++k)
    {
      const double t = kTwoPi * k / np;
      for (int s = 0; s < ns; ++s)
      {
        const double r =
            10 + coefficients(0, s) * std::cos(t) + coefficients(1, s) * std::sin(2 * t);
        X.block<3, 1>(3 * k, s) << r * std::cos(t), r * std::sin(t), 0.0;
      }
    }
    return X;
  };
  const double mu1 = descriptionLength(sampled(250), 0.01).value;
  const double mu4 = descriptionLength(sampled(1000), 0.01).value;
  EXPECT_GT(mu1, 2.0);
  EXPECT_NEAR(mu1, mu4, 1e-6);
  // The control: a cut-off fixed on lambda itself (2.5 mm^2, i.e. 0.01 per landmark at
  // n_p = 250) gains about ln 4 per mode when n_p grows fourfold.
  const double fixed4 = descriptionLength(sampled(1000), 2.5 / 1000.0).value;
  EXPECT_NEAR(fixed4 - mu1, 2.0 * std::log(4.0), 0.05);
}

TEST(PointDistributionModel, ModesAreTheCovariancesEigenvectors)
{
  const Eigen::MatrixXd X = randomMatrix(21, 6, 5);
  const PointDistributionModel model = buildPointDistributionModel(X);
  ASSERT_EQ(model.variances.size(), 5);
  const Eigen::MatrixXd Xc = X.colwise() - X.rowwise().mean();
  const Eigen::MatrixXd C = Xc * Xc.transpose() / 5.0;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(C);
  for (int k = 0; k < 5; ++k)
  {
    EXPECT_NEAR(model.variances(k), eigen.eigenvalues()(20 - k), 1e-10);
    EXPECT_NEAR((C * model.modes.col(k) - model.variances(k) * model.modes.col(k)).norm(), 0.0,
                1e-9);
  }
  EXPECT_NEAR((model.modes.transpose() * model.modes - Eigen::MatrixXd::Identity(5, 5)).norm(), 0.0,
              1e-10);
  // Every subject is reconstructed from its coefficients.
  const Eigen::MatrixXd back =
      (model.modes * model.coefficients.transpose()).colwise() + model.mean;
  EXPECT_LT((back - X).cwiseAbs().maxCoeff(), 1e-10);
}
