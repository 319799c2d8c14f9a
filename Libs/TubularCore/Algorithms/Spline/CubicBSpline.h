#pragma once

// The uniform cubic B-spline kernel of Eq. 3.3 (thesis §3.3.2) and what the cylindrical
// surfaces and reparameterizations build on it: the four weights of the basis functions that
// support a point, their derivatives, and exact integrals of products of shifted kernels.

#include <array>
#include <cmath>

namespace tubular::spline
{

/// beta(t) of Eq. 3.3: (3|t|^3 - 6t^2 + 4)/6 on [0, 1), (2 - |t|)^3/6 on [1, 2), 0 beyond.
inline double kernel(double t)
{
  const double a = std::abs(t);
  if (a < 1.0)
  {
    return (3.0 * a * a * a - 6.0 * a * a + 4.0) / 6.0;
  }
  if (a < 2.0)
  {
    const double b = 2.0 - a;
    return b * b * b / 6.0;
  }
  return 0.0;
}

/// d beta / dt.
inline double kernelDerivative(double t)
{
  const double a = std::abs(t);
  const double sign = t < 0.0 ? -1.0 : 1.0;
  if (a < 1.0)
  {
    return sign * (1.5 * a * a - 2.0 * a);
  }
  if (a < 2.0)
  {
    const double b = 2.0 - a;
    return -sign * 0.5 * b * b;
  }
  return 0.0;
}

/// The basis functions beta(t - k) that are non-zero at t: k = first .. first + 3, with their
/// values and derivatives with respect to t.
struct Span
{
  int first = 0;
  std::array<double, 4> value{};
  std::array<double, 4> derivative{};
};

/// The span at t, for knots at the integers. `lastInterval` clamps t into [0, lastInterval + 1]
/// and keeps first <= lastInterval - 1 (so that t at the right end uses the last interval);
/// pass a negative value for no clamping.
inline Span span(double t, int lastInterval = -1)
{
  double cell = std::floor(t);
  if (lastInterval >= 0)
  {
    if (t < 0.0)
    {
      t = 0.0;
      cell = 0.0;
    }
    if (cell > lastInterval)
    {
      cell = lastInterval;
      t = std::fmin(t, lastInterval + 1.0);
    }
  }
  const double s = t - cell;
  const double r = 1.0 - s;
  Span out;
  out.first = static_cast<int>(cell) - 1;
  out.value = {r * r * r / 6.0, (3.0 * s * s * s - 6.0 * s * s + 4.0) / 6.0,
               (-3.0 * s * s * s + 3.0 * s * s + 3.0 * s + 1.0) / 6.0, s * s * s / 6.0};
  out.derivative = {-0.5 * r * r, 1.5 * s * s - 2.0 * s, -1.5 * s * s + s + 0.5, 0.5 * s * s};
  return out;
}

/// Integer modulo with a non-negative result.
inline int wrapIndex(int i, int n)
{
  const int m = i % n;
  return m < 0 ? m + n : m;
}

/// Integral over the whole line of beta(t) beta(t + d) (derivatives = false) or of
/// beta'(t) beta'(t + d) (derivatives = true), for integer d; exact (Gauss-Legendre per unit
/// interval). For d = 0..3: 151/315, 397/1680, 1/42, 1/5040 and 2/3, -1/8, -1/5, -1/120.
double shiftedProductIntegral(int d, bool derivatives);

/// Integral over [a, b] (a, b integers) of beta(t - j) beta(t - l) or of their derivatives.
double productIntegral(int j, int l, int a, int b, bool derivatives);

} // namespace tubular::spline
