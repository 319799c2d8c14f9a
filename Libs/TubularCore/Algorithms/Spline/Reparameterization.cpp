#include "Spline/Reparameterization.h"

#include "Core/Errors.h"
#include "Parameterization/CylindricalMap.h"
#include "Spline/CubicBSpline.h"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace tubular::spline
{

ReparameterizationGrid::ReparameterizationGrid(int around, int along, double length)
    : around_(around), along_(along), length_(length)
{
  if (around < 3 || along < 2 || !(length > 0.0) || !std::isfinite(length))
  {
    throw InvalidInputError("a reparameterization grid needs at least 3 x 2 knots and a "
                            "positive length (got " +
                            std::to_string(around) + " x " + std::to_string(along) + ")");
  }
  spacing_[0] = kTwoPi / around;
  spacing_[1] = length / (along - 1);
  // Periodic direction: the Gram entry of knots i and k sums the whole-line integrals of every
  // periodic copy (errata E8's closed forms for d = 0..3, times the spacing).
  angleGram_ = Eigen::MatrixXd::Zero(around, around);
  angleDerivativeGram_ = Eigen::MatrixXd::Zero(around, around);
  for (int i = 0; i < around; ++i)
  {
    for (int d = -3; d <= 3; ++d)
    {
      const int k = wrapIndex(i + d, around);
      angleGram_(i, k) += spacing_[0] * shiftedProductIntegral(d, false);
      angleDerivativeGram_(i, k) += spacing_[0] * shiftedProductIntegral(d, true);
    }
  }
  // Axial direction: knots j = -1 .. along, integrals truncated to [0, h].
  const int m = along + 2;
  axialGram_ = Eigen::MatrixXd::Zero(m, m);
  axialDerivativeGram_ = Eigen::MatrixXd::Zero(m, m);
  for (int j = -1; j <= along; ++j)
  {
    for (int l = -1; l <= along; ++l)
    {
      axialGram_(j + 1, l + 1) = spacing_[1] * productIntegral(j, l, 0, along - 1, false);
      axialDerivativeGram_(j + 1, l + 1) = spacing_[1] * productIntegral(j, l, 0, along - 1, true);
    }
  }
}

ReparameterizationGrid ReparameterizationGrid::forLevel(int level, double length)
{
  if (level < 1 || level > 8)
  {
    throw InvalidInputError("reparameterization level " + std::to_string(level) +
                            " is outside 1..8");
  }
  const int scale = 1 << (level - 1);
  const int ratio = std::max(1, static_cast<int>(std::lround(3.0 * length / kTwoPi)));
  return ReparameterizationGrid(3 * scale, scale * ratio + 1, length);
}

ReparameterizationGrid ReparameterizationGrid::refined() const
{
  return ReparameterizationGrid(2 * around_, 2 * (along_ - 1) + 1, length_);
}

Displacement ReparameterizationGrid::expand(const Eigen::VectorXd& parameters) const
{
  const int m = along_ + 2;
  Displacement d;
  d.angle.resize(around_, m);
  d.axial = Eigen::MatrixXd::Zero(around_, m);
  for (int i = 0; i < around_; ++i)
  {
    for (int c = 0; c < m; ++c)
    {
      d.angle(i, c) = parameters(i * m + c);
    }
    for (int j = 1; j <= along_ - 2; ++j)
    {
      d.axial(i, j + 1) = parameters(angleParameterCount() + i * (along_ - 2) + (j - 1));
    }
    if (along_ > 2)
    {
      d.axial(i, 0) = -d.axial(i, 2);                   // j = -1 mirrors j = 1
      d.axial(i, along_ + 1) = -d.axial(i, along_ - 1); // j = along mirrors j = along - 2
    }
  }
  return d;
}

Eigen::VectorXd ReparameterizationGrid::pullBack(const Displacement& g) const
{
  const int m = along_ + 2;
  Eigen::VectorXd out = Eigen::VectorXd::Zero(parameterCount());
  for (int i = 0; i < around_; ++i)
  {
    for (int c = 0; c < m; ++c)
    {
      out(i * m + c) = g.angle(i, c);
    }
    if (along_ <= 2)
    {
      continue;
    }
    const int base = angleParameterCount() + i * (along_ - 2);
    for (int j = 1; j <= along_ - 2; ++j)
    {
      out(base + j - 1) += g.axial(i, j + 1);
    }
    out(base) -= g.axial(i, 0);
    out(base + along_ - 3) -= g.axial(i, along_ + 1);
  }
  return out;
}

Eigen::VectorXd ReparameterizationGrid::restrict(const Displacement& d) const
{
  const int m = along_ + 2;
  Eigen::VectorXd out(parameterCount());
  for (int i = 0; i < around_; ++i)
  {
    for (int c = 0; c < m; ++c)
    {
      out(i * m + c) = d.angle(i, c);
    }
    for (int j = 1; j <= along_ - 2; ++j)
    {
      out(angleParameterCount() + i * (along_ - 2) + j - 1) = d.axial(i, j + 1);
    }
  }
  return out;
}

MappedPoint ReparameterizationGrid::map(const Displacement& d, double angle, double axial) const
{
  const Span s0 = span(wrapAngle(angle) / spacing_[0]);
  const Span s1 = span(axial / spacing_[1], along_ - 2);
  double v0 = 0.0, v1 = 0.0, d00 = 0.0, d01 = 0.0, d10 = 0.0, d11 = 0.0;
  for (int a = 0; a < 4; ++a)
  {
    const int i = wrapIndex(s0.first + a, around_);
    for (int b = 0; b < 4; ++b)
    {
      const int c = s1.first + b + 1;
      const double w = s0.value[a] * s1.value[b];
      const double w0 = s0.derivative[a] * s1.value[b] / spacing_[0];
      const double w1 = s0.value[a] * s1.derivative[b] / spacing_[1];
      v0 += w * d.angle(i, c);
      v1 += w * d.axial(i, c);
      d00 += w0 * d.angle(i, c);
      d01 += w1 * d.angle(i, c);
      d10 += w0 * d.axial(i, c);
      d11 += w1 * d.axial(i, c);
    }
  }
  MappedPoint out;
  out.value = Eigen::Vector2d(angle + v0, axial + v1);
  out.jacobian << 1.0 + d00, d01, d10, 1.0 + d11;
  return out;
}

void ReparameterizationGrid::addParameterGradient(double angle, double axial,
                                                  const Eigen::Vector2d& g,
                                                  Eigen::VectorXd& gradient) const
{
  const Span s0 = span(wrapAngle(angle) / spacing_[0]);
  const Span s1 = span(axial / spacing_[1], along_ - 2);
  const int m = along_ + 2;
  const int axialBase = angleParameterCount();
  for (int a = 0; a < 4; ++a)
  {
    const int i = wrapIndex(s0.first + a, around_);
    for (int b = 0; b < 4; ++b)
    {
      const int j = s1.first + b;
      const double w = s0.value[a] * s1.value[b];
      gradient(i * m + j + 1) += w * g(0);
      if (along_ <= 2)
      {
        continue;
      }
      const int row = axialBase + i * (along_ - 2);
      if (j >= 1 && j <= along_ - 2)
      {
        gradient(row + j - 1) += w * g(1);
      }
      else if (j == -1)
      {
        gradient(row) -= w * g(1);
      }
      else if (j == along_)
      {
        gradient(row + along_ - 3) -= w * g(1);
      }
    }
  }
}

double ReparameterizationGrid::dirichletEnergy(const Eigen::VectorXd& parameters,
                                               Eigen::VectorXd* gradient) const
{
  const Displacement d = expand(parameters);
  const double s0 = 1.0 / (spacing_[0] * spacing_[0]);
  const double s1 = 1.0 / (spacing_[1] * spacing_[1]);
  Displacement g;
  double energy = 0.0;
  for (int c = 0; c < 2; ++c)
  {
    const Eigen::MatrixXd& D = c == 0 ? d.angle : d.axial;
    const Eigen::MatrixXd MD =
        s0 * (angleDerivativeGram_ * D * axialGram_) + s1 * (angleGram_ * D * axialDerivativeGram_);
    energy += (D.array() * MD.array()).sum();
    (c == 0 ? g.angle : g.axial) = 2.0 * MD;
  }
  if (gradient)
  {
    *gradient = pullBack(g);
  }
  return energy;
}

namespace
{

// One Lane-Riesenfeld step along the rows (periodic) of a matrix.
Eigen::MatrixXd refineRows(const Eigen::MatrixXd& c)
{
  const int n = static_cast<int>(c.rows());
  Eigen::MatrixXd out(2 * n, c.cols());
  for (int i = 0; i < n; ++i)
  {
    const auto previous = c.row(wrapIndex(i - 1, n));
    const auto next = c.row(wrapIndex(i + 1, n));
    out.row(2 * i) = (previous + 6.0 * c.row(i) + next) / 8.0;
    out.row(2 * i + 1) = (c.row(i) + next) / 2.0;
  }
  return out;
}

// One step along the columns j = -1 .. along (column j + 1), open: new columns -1 .. 2 along - 1.
Eigen::MatrixXd refineColumns(const Eigen::MatrixXd& c)
{
  const int along = static_cast<int>(c.cols()) - 2;
  const int refinedAlong = 2 * (along - 1) + 1;
  Eigen::MatrixXd out(c.rows(), refinedAlong + 2);
  const auto column = [&](int j) { return c.col(j + 1); };
  for (int j = -1; j <= along - 1; ++j)
  {
    out.col(2 * j + 1 + 1) = (column(j) + column(j + 1)) / 2.0;
  }
  for (int j = 0; j <= along - 1; ++j)
  {
    out.col(2 * j + 1) = (column(j - 1) + 6.0 * column(j) + column(j + 1)) / 8.0;
  }
  return out;
}

} // namespace

Eigen::VectorXd ReparameterizationGrid::refine(const Eigen::VectorXd& parameters) const
{
  const Displacement d = expand(parameters);
  Displacement r;
  r.angle = refineColumns(refineRows(d.angle));
  r.axial = refineColumns(refineRows(d.axial));
  return refined().restrict(r);
}

double ReparameterizationGrid::minimumJacobianDeterminant(const Displacement& d, int samplesAround,
                                                          int samplesAlong) const
{
  samplesAround = std::max(samplesAround, 1);
  samplesAlong = std::max(samplesAlong, 2);
  // The displacement's derivatives on the whole sample grid as tensor products of the two
  // directions' basis matrices: d rho_c / du0 = B0' D_c B1^T / D0, d rho_c / du1 = B0 D_c B1'^T /
  // D1.
  const int m = along_ + 2;
  Eigen::MatrixXd B0 = Eigen::MatrixXd::Zero(samplesAround, around_), B0d = B0;
  for (int i = 0; i < samplesAround; ++i)
  {
    const Span s = span((i + 0.5) * around_ / samplesAround);
    for (int a = 0; a < 4; ++a)
    {
      const int k = wrapIndex(s.first + a, around_);
      B0(i, k) += s.value[a];
      B0d(i, k) += s.derivative[a] / spacing_[0];
    }
  }
  Eigen::MatrixXd B1 = Eigen::MatrixXd::Zero(samplesAlong, m), B1d = B1;
  for (int j = 0; j < samplesAlong; ++j)
  {
    const Span s = span((along_ - 1.0) * j / (samplesAlong - 1), along_ - 2);
    for (int b = 0; b < 4; ++b)
    {
      B1(j, s.first + b + 1) += s.value[b];
      B1d(j, s.first + b + 1) += s.derivative[b] / spacing_[1];
    }
  }
  const Eigen::MatrixXd angleAcross = B0d * d.angle, angleAlong = B0 * d.angle;
  const Eigen::MatrixXd axialAcross = B0d * d.axial, axialAlong = B0 * d.axial;
  const Eigen::ArrayXXd d00 = (angleAcross * B1.transpose()).array();
  const Eigen::ArrayXXd d01 = (angleAlong * B1d.transpose()).array();
  const Eigen::ArrayXXd d10 = (axialAcross * B1.transpose()).array();
  const Eigen::ArrayXXd d11 = (axialAlong * B1d.transpose()).array();
  return ((1.0 + d00) * (1.0 + d11) - d01 * d10).minCoeff();
}

} // namespace tubular::spline
