#include "Statistics/Outliers.h"

#include "Core/Errors.h"

#include <Eigen/Eigenvalues>

#include <boost/math/distributions/fisher_f.hpp>

#include <cmath>
#include <string>

namespace tubular::stats
{

OutlierReport leaveOneOutOutliers(const Eigen::MatrixXd& X, double fraction, double quantile)
{
  const int ns = static_cast<int>(X.cols());
  if (ns < 4)
  {
    throw InvalidInputError("outliers need at least 4 subjects (got " + std::to_string(ns) + ")");
  }
  if (!X.allFinite())
  {
    throw InvalidInputError("the landmark matrix holds non-finite coordinates");
  }
  // Centred on the whole population's mean: a common shift changes none of the distances.
  const Eigen::MatrixXd Y = X.colwise() - X.rowwise().mean();
  const Eigen::MatrixXd G = Y.transpose() * Y;
  const int n = ns - 1;
  OutlierReport r;
  r.distance.resize(ns);
  r.modes.resize(ns);
  r.threshold.resize(ns);
  r.outlier.resize(ns);
  for (int i = 0; i < ns; ++i)
  {
    std::vector<int> others;
    for (int j = 0; j < ns; ++j)
    {
      if (j != i)
      {
        others.push_back(j);
      }
    }
    // The others' Gram matrix, centred on their own mean: Xc^T Xc = H G_oo H.
    Eigen::MatrixXd Goo(n, n);
    Eigen::VectorXd Goi(n);
    for (int a = 0; a < n; ++a)
    {
      Goi(a) = G(others[a], i);
      for (int b = 0; b < n; ++b)
      {
        Goo(a, b) = G(others[a], others[b]);
      }
    }
    const Eigen::MatrixXd H =
        Eigen::MatrixXd::Identity(n, n) - Eigen::MatrixXd::Constant(n, n, 1.0 / n);
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(H * Goo * H);
    // Xc^T (y_i - mean of the others) = H (G_oi - G_oo 1 / n).
    const Eigen::VectorXd projection = H * (Goi - Goo * Eigen::VectorXd::Constant(n, 1.0 / n));
    const Eigen::VectorXd values = eigen.eigenvalues().reverse(); // sum of squares per mode
    const double total = values.cwiseMax(0.0).sum();
    int p = 0;
    double held = 0.0;
    while (p < n - 2 && values(p) > 1e-12 * total && held < fraction * total)
    {
      held += values(p++);
    }
    p = std::max(1, p);
    double d2 = 0.0;
    for (int k = 0; k < p; ++k)
    {
      const Eigen::VectorXd v = eigen.eigenvectors().col(n - 1 - k);
      // The unit mode is Xc v / sqrt(s), its variance lambda = s / (n - 1): b / sqrt(lambda).
      const double s = values(k);
      const double b = v.dot(projection) / std::sqrt(s);
      d2 += b * b / (s / (n - 1));
    }
    const boost::math::fisher_f_distribution<double> f(p, n - p);
    const double scale =
        static_cast<double>(p) * (n + 1) * (n - 1) / (n * static_cast<double>(n - p));
    const double limit = scale * boost::math::quantile(f, quantile);
    r.distance(i) = std::sqrt(d2);
    r.modes(i) = p;
    r.threshold(i) = std::sqrt(limit);
    r.outlier(i) = d2 > limit;
  }
  return r;
}

} // namespace tubular::stats
