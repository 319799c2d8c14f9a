#pragma once

// Which subjects of a corresponded population lie far outside the others: each subject's
// Mahalanobis distance from the model of the other subjects (leave one out, so that an outlier
// does not make its own mode), over the modes that hold a fraction of their variance, against
// the quantile of Hotelling's T^2 for a new observation.

#include <Eigen/Core>

namespace tubular::stats
{

struct OutlierReport
{
  Eigen::VectorXd distance;  // per subject, in standard deviations
  Eigen::VectorXi modes;     // the modes of the others' model it was measured over
  Eigen::VectorXd threshold; // the distance at the quantile (per subject: the mode counts vary)
  Eigen::Matrix<bool, Eigen::Dynamic, 1> outlier;
};

/// `X`: 3 n_p x n_s landmarks (n_s >= 4). Over the others' modes holding `fraction` of their
/// variance (at most n_s - 3 of them), d_i^2 = sum_k b_k^2 / lambda_k; subject i is an outlier
/// when d_i^2 exceeds the `quantile` point of p (n + 1)(n - 1) / (n (n - p)) F(p, n - p), the
/// distribution of T^2 for a new observation of a p-variate normal population sampled n times
/// (n = n_s - 1). Computed from the Gram matrix once: O(n_p n_s^2 + n_s^4).
OutlierReport leaveOneOutOutliers(const Eigen::MatrixXd& X, double fraction = 0.99,
                                  double quantile = 0.999);

} // namespace tubular::stats
