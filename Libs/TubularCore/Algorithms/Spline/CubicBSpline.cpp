#include "Spline/CubicBSpline.h"

#include <algorithm>

namespace tubular::spline
{

namespace
{

// Four-point Gauss-Legendre on [0, 1]: exact for the degree-6 products of two cubics.
constexpr std::array<double, 4> kGaussNodes = {0.0694318442029737, 0.3300094782075719,
                                               0.6699905217924281, 0.9305681557970263};
constexpr std::array<double, 4> kGaussWeights = {0.1739274225687269, 0.3260725774312731,
                                                 0.3260725774312731, 0.1739274225687269};

} // namespace

double productIntegral(int j, int l, int a, int b, bool derivatives)
{
  // Only the unit intervals where both functions are non-zero contribute.
  const int from = std::max({a, j - 2, l - 2});
  const int to = std::min({b, j + 2, l + 2});
  double sum = 0.0;
  for (int cell = from; cell < to; ++cell)
  {
    for (int q = 0; q < 4; ++q)
    {
      const double t = cell + kGaussNodes[q];
      const double f = derivatives ? kernelDerivative(t - j) * kernelDerivative(t - l)
                                   : kernel(t - j) * kernel(t - l);
      sum += kGaussWeights[q] * f;
    }
  }
  return sum;
}

double shiftedProductIntegral(int d, bool derivatives)
{
  return productIntegral(0, d, -4, 4, derivatives);
}

} // namespace tubular::spline
