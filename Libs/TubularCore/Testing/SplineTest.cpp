// Cylindrical B-spline surfaces and reparameterizations (thesis §3.3.2, §3.6, appendix A;
// errata E4, E6, E7, E8).

#include "Core/Random.h"
#include "Parameterization/CylindricalMap.h"
#include "Spline/CubicBSpline.h"
#include "Spline/CylindricalSurface.h"
#include "Spline/Reparameterization.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

using namespace tubular;
using namespace tubular::spline;

namespace
{

Eigen::VectorXd randomParameters(const ReparameterizationGrid& grid, double fraction,
                                 std::uint64_t seed)
{
  Random random(seed);
  Eigen::VectorXd x(grid.parameterCount());
  for (int p = 0; p < grid.parameterCount(); ++p)
  {
    const double spacing =
        p < grid.angleParameterCount() ? grid.angleSpacing() : grid.axialSpacing();
    x(p) = random.uniform(-fraction, fraction) * spacing;
  }
  return x;
}

// Eq. 3.30 summed literally over the unwrapped knots i = -1 .. n0 + 1, j = -1 .. n1, with the
// periodic ties of Eq. 3.31 and the given rule for the axial end rows; returns rho and d rho / du.
struct Literal
{
  Eigen::Vector2d value;
  Eigen::Matrix2d jacobian;
};

Literal literalMap(const ReparameterizationGrid& grid, const Displacement& d, double u0, double u1,
                   bool printedEndRows = false)
{
  const int n0 = grid.around(), n1 = grid.along();
  const double D0 = grid.angleSpacing(), D1 = grid.axialSpacing();
  Literal out{Eigen::Vector2d::Zero(), Eigen::Matrix2d::Zero()};
  for (int i = -1; i <= n0 + 1; ++i)
  {
    const int row = ((i % n0) + n0) % n0; // Eq. 3.31
    for (int j = -1; j <= n1; ++j)
    {
      double a = d.angle(row, j + 1), b = d.axial(row, j + 1);
      if (printedEndRows)
      {
        // Eq. 3.32 as printed ties rows n_u(0) - 1 and n_u(0) (the angular count) and leaves the
        // true end rows free (here: displaced like an interior row).
        if (j == n0 - 1)
        {
          b = 0.0;
        }
        else if (j == n0)
        {
          b = -d.axial(row, n0 - 2 + 1);
        }
        else if (j == n1 - 1 || j == n1)
        {
          b = d.axial(row, j - 3 + 1);
        }
      }
      const double t0 = u0 / D0 - i, t1 = u1 / D1 - j;
      const double w = kernel(t0) * kernel(t1);
      const Eigen::Vector2d knot(i * D0 + a, j * D1 + b);
      out.value += w * knot;
      out.jacobian.col(0) += kernelDerivative(t0) * kernel(t1) / D0 * knot;
      out.jacobian.col(1) += kernel(t0) * kernelDerivative(t1) / D1 * knot;
    }
  }
  return out;
}

} // namespace

TEST(CubicBSpline, ShiftedProductIntegralsHaveTheClosedForms)
{
  const double values[] = {151.0 / 315.0, 397.0 / 1680.0, 1.0 / 42.0, 1.0 / 5040.0};
  const double derivatives[] = {2.0 / 3.0, -1.0 / 8.0, -1.0 / 5.0, -1.0 / 120.0};
  for (int d = 0; d <= 3; ++d)
  {
    EXPECT_NEAR(shiftedProductIntegral(d, false), values[d], 1e-15) << d;
    EXPECT_NEAR(shiftedProductIntegral(d, true), derivatives[d], 1e-15) << d;
    EXPECT_NEAR(shiftedProductIntegral(-d, true), derivatives[d], 1e-15) << d;
  }
  EXPECT_EQ(shiftedProductIntegral(4, false), 0.0);
}

TEST(CubicBSpline, SpanMatchesTheKernel)
{
  for (double t : {0.0, 0.3, 2.75, 5.999})
  {
    const Span s = span(t);
    double sum = 0.0;
    for (int a = 0; a < 4; ++a)
    {
      EXPECT_NEAR(s.value[a], kernel(t - (s.first + a)), 1e-15);
      EXPECT_NEAR(s.derivative[a], kernelDerivative(t - (s.first + a)), 1e-15);
      sum += s.value[a];
    }
    EXPECT_NEAR(sum, 1.0, 1e-15);
  }
}

TEST(Reparameterization, ConstraintsHoldAtTheEndsAndTheSeam)
{
  // Errata E4's check: a 6 x 9 grid, h = 23.81, random admissible displacements up to 0.3 D.
  const double h = 23.81;
  const ReparameterizationGrid grid(6, 9, h);
  const Displacement d = grid.expand(randomParameters(grid, 0.3, 11));
  double endError = 0.0, seamValue = 0.0, seamSlope = 0.0, literalError = 0.0;
  for (int m = 0; m < 200; ++m)
  {
    const double u0 = kTwoPi * m / 200.0;
    endError = std::max(endError, std::abs(grid.map(d, u0, 0.0).value(1)));
    endError = std::max(endError, std::abs(grid.map(d, u0, h).value(1) - h));
    const double u1 = h * m / 199.0;
    const auto atZero = grid.map(d, 0.0, u1);
    const Literal atTwoPi = literalMap(grid, d, kTwoPi, u1);
    seamValue = std::max(
        seamValue,
        (atTwoPi.value - atZero.value - Eigen::Vector2d(kTwoPi, 0.0)).cwiseAbs().maxCoeff());
    seamSlope = std::max(seamSlope, (atTwoPi.jacobian - atZero.jacobian).cwiseAbs().maxCoeff());
    const double v0 = kTwoPi * ((m * 37) % 200) / 200.0 + 0.01;
    const Literal literal = literalMap(grid, d, v0, u1);
    const auto mapped = grid.map(d, v0, u1);
    literalError = std::max(literalError, (literal.value - mapped.value).cwiseAbs().maxCoeff());
    literalError =
        std::max(literalError, (literal.jacobian - mapped.jacobian).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(endError, 1e-12);
  EXPECT_LT(seamValue, 1e-12);
  EXPECT_LT(seamSlope, 1e-12);
  EXPECT_LT(literalError, 1e-12);
  // The control: Eq. 3.32 with its printed indices moves the second end off its circle.
  double printedError = 0.0;
  for (int m = 0; m < 200; ++m)
  {
    const Literal printed = literalMap(grid, d, kTwoPi * m / 200.0, h, true);
    printedError = std::max(printedError, std::abs(printed.value(1) - h));
  }
  EXPECT_GT(printedError, 0.05);
}

TEST(Reparameterization, GridsNestAndRefinementIsExact)
{
  for (double h : {kTwoPi, 4.0 * kTwoPi, 23.81})
  {
    const ReparameterizationGrid level1 = ReparameterizationGrid::forLevel(1, h);
    const ReparameterizationGrid level2 = ReparameterizationGrid::forLevel(2, h);
    EXPECT_EQ(level1.refined().around(), level2.around());
    EXPECT_EQ(level1.refined().along(), level2.along());
    EXPECT_EQ(level1.around(), 3);
    if (h == kTwoPi)
    {
      EXPECT_EQ(level1.along(), 4); // the 3 x 4 grid of Fig. 3.5a
    }
    for (int L = 1; L <= 2; ++L)
    {
      const ReparameterizationGrid coarse = ReparameterizationGrid::forLevel(L, h);
      const Eigen::VectorXd x = randomParameters(coarse, 0.3, 5 + L);
      const ReparameterizationGrid fine = coarse.refined();
      const Eigen::VectorXd y = coarse.refine(x);
      ASSERT_EQ(y.size(), fine.parameterCount());
      const Displacement dc = coarse.expand(x), df = fine.expand(y);
      double error = 0.0;
      Random random(3);
      for (int m = 0; m < 500; ++m)
      {
        const double u0 = random.uniform(0.0, kTwoPi), u1 = random.uniform(0.0, h);
        error = std::max(
            error,
            (coarse.map(dc, u0, u1).value - fine.map(df, u0, u1).value).cwiseAbs().maxCoeff());
      }
      EXPECT_LT(error, 1e-12) << "h = " << h << ", level " << L;
      // The refined field satisfies the ties it was read back from.
      EXPECT_LT((fine.restrict(df) - y).cwiseAbs().maxCoeff(), 1e-15);
    }
  }
}

TEST(Reparameterization, DirichletEnergyEqualsQuadratureAndItsGradientTheDifferences)
{
  const double h = 3.0 * M_PI;
  const ReparameterizationGrid grid(5, 6, h);
  const Eigen::VectorXd x = randomParameters(grid, 0.3, 21);
  Eigen::VectorXd gradient;
  const double energy = grid.dirichletEnergy(x, &gradient);
  // Eq. 3.34 by dense midpoint quadrature of |d rho / du - I|^2.
  const Displacement d = grid.expand(x);
  const int n = 700;
  double quadrature = 0.0;
  for (int a = 0; a < n; ++a)
  {
    for (int b = 0; b < n; ++b)
    {
      const auto m = grid.map(d, kTwoPi * (a + 0.5) / n, h * (b + 0.5) / n);
      quadrature += (m.jacobian - Eigen::Matrix2d::Identity()).squaredNorm();
    }
  }
  quadrature *= kTwoPi * h / (static_cast<double>(n) * n);
  EXPECT_GT(energy, 0.0);
  EXPECT_NEAR(energy, quadrature, 1e-4 * energy);
  // The gradient with respect to the free parameters, through the ties.
  double worst = 0.0;
  const double step = 1e-6;
  for (int p = 0; p < grid.parameterCount(); ++p)
  {
    Eigen::VectorXd plus = x, minus = x;
    plus(p) += step;
    minus(p) -= step;
    const double fd = (grid.dirichletEnergy(plus) - grid.dirichletEnergy(minus)) / (2.0 * step);
    worst = std::max(worst, std::abs(fd - gradient(p)));
  }
  EXPECT_LT(worst, 1e-7 * gradient.cwiseAbs().maxCoeff());
}

TEST(Reparameterization, ParameterGradientMatchesDifferences)
{
  const double h = 23.81;
  const ReparameterizationGrid grid(6, 9, h);
  const Eigen::VectorXd x = randomParameters(grid, 0.3, 8);
  const Eigen::Vector2d g(0.7, -1.3);
  Eigen::VectorXd analytic = Eigen::VectorXd::Zero(grid.parameterCount());
  const double u0 = 6.1, u1 = 0.9; // near the seam and near the first end
  grid.addParameterGradient(u0, u1, g, analytic);
  const double step = 1e-6;
  double worst = 0.0;
  for (int p = 0; p < grid.parameterCount(); ++p)
  {
    Eigen::VectorXd plus = x, minus = x;
    plus(p) += step;
    minus(p) -= step;
    const double fd = (g.dot(grid.map(grid.expand(plus), u0, u1).value) -
                       g.dot(grid.map(grid.expand(minus), u0, u1).value)) /
                      (2.0 * step);
    worst = std::max(worst, std::abs(fd - analytic(p)));
  }
  EXPECT_LT(worst, 1e-9);
}

TEST(Reparameterization, FoldCheckSeesFolds)
{
  const ReparameterizationGrid grid(6, 7, kTwoPi);
  EXPECT_NEAR(grid.minimumJacobianDeterminant(
                  grid.expand(Eigen::VectorXd::Zero(grid.parameterCount())), 24, 28),
              1.0, 1e-12);
  // Errata E5: amplitudes of 0.6 D never fold; 1.5 D nearly always does.
  EXPECT_GT(grid.minimumJacobianDeterminant(grid.expand(randomParameters(grid, 0.6, 2)), 24, 28),
            0.0);
  int folded = 0;
  for (int seed = 0; seed < 10; ++seed)
  {
    folded += grid.minimumJacobianDeterminant(grid.expand(randomParameters(grid, 1.5, 100 + seed)),
                                              24, 28) <= 0.0;
  }
  EXPECT_GE(folded, 8);
}

TEST(Reparameterization, FoldCheckIsTheDeterminantOfTheMapOnGridsOfUnequalSpacing)
{
  // Knot spacings of 0.52 around and 10 along (a missing 1 / spacing in a derivative would show
  // a factor of 20 between the two): the check's smallest det J equals the smallest det J of
  // the map's own central differences at the same points.
  const ReparameterizationGrid grid(12, 5, 40.0);
  const Eigen::VectorXd parameters = randomParameters(grid, 0.35, 17);
  const Displacement d = grid.expand(parameters);
  const int around = 36, along = 21;
  double smallest = std::numeric_limits<double>::infinity();
  const double step = 1e-6;
  for (int i = 0; i < around; ++i)
  {
    for (int j = 0; j < along; ++j)
    {
      const double u0 = (i + 0.5) * kTwoPi / around;
      const double u1 = std::clamp(40.0 * j / (along - 1), step, 40.0 - step);
      const Eigen::Vector2d a =
          (grid.map(d, u0 + step, u1).value - grid.map(d, u0 - step, u1).value) / (2 * step);
      const Eigen::Vector2d b =
          (grid.map(d, u0, u1 + step).value - grid.map(d, u0, u1 - step).value) / (2 * step);
      smallest = std::min(smallest, a(0) * b(1) - a(1) * b(0));
    }
  }
  EXPECT_NEAR(grid.minimumJacobianDeterminant(d, around, along), smallest, 1e-5);
  EXPECT_LT(smallest, 0.9) << "the map must be far enough from the identity to tell";
}

TEST(CylindricalSurface, KnotCellsAreSquare)
{
  // Errata E20: 16 intervals around, and along as many intervals of the same size as h holds.
  for (const double h : {6.3, 14.0, 23.81, 40.0})
  {
    const int along = alongKnotCount(16, h);
    const double around = kTwoPi / 16.0, axial = h / (along - 1);
    EXPECT_LE(std::abs(axial - around), 0.5 * around / (along - 1) + 1e-12) << "h = " << h;
  }
}

TEST(CylindricalSurface, FitRecoversASplineAndApproximatesACylinder)
{
  const double h = 20.0;
  // A surface that is itself a B-spline is recovered exactly.
  CylindricalSurface truth;
  truth.around = 8;
  truth.along = alongKnotCount(8, h);
  truth.length = h;
  truth.control.resize(truth.around * (truth.along + 2), 3);
  Random random(4);
  for (Eigen::Index r = 0; r < truth.control.rows(); ++r)
  {
    truth.control.row(r) << random.uniform(-1, 1), random.uniform(-1, 1), random.uniform(-1, 1);
  }
  const auto samples = uniformParameterSamples(4000, h);
  Eigen::Matrix<double, Eigen::Dynamic, 3> points(samples.rows(), 3);
  for (Eigen::Index k = 0; k < samples.rows(); ++k)
  {
    points.row(k) = truth.point(samples(k, 0), samples(k, 1)).transpose();
  }
  const CylindricalSurface fit =
      fitCylindricalSurface(samples, points, truth.around, truth.along, h);
  EXPECT_LT((fit.control - truth.control).cwiseAbs().maxCoeff(), 1e-9);

  // A cylinder of radius 5 with 16 knots around: the error of a cubic spline circle.
  const double radius = 5.0;
  for (Eigen::Index k = 0; k < samples.rows(); ++k)
  {
    points.row(k) << radius * std::cos(samples(k, 0)), radius * std::sin(samples(k, 0)),
        3.0 * samples(k, 1);
  }
  const CylindricalSurface cylinder =
      fitCylindricalSurface(samples, points, 16, alongKnotCount(16, h), h);
  double worst = 0.0;
  for (int m = 0; m < 300; ++m)
  {
    const double u0 = random.uniform(0.0, kTwoPi), u1 = random.uniform(0.0, h);
    Eigen::Vector3d d0, d1;
    const Eigen::Vector3d x = cylinder.point(u0, u1, d0, d1);
    worst = std::max(worst, std::abs(std::hypot(x(0), x(1)) - radius));
    EXPECT_NEAR(x(2), 3.0 * u1, 1e-6);
    // Derivatives against the analytic ones of the cylinder.
    EXPECT_NEAR(d0(0), -radius * std::sin(u0), 2e-2);
    EXPECT_NEAR(d1(2), 3.0, 1e-6);
  }
  EXPECT_LT(worst, 1e-3 * radius);
}
