#pragma once

// The point distribution model of a corresponded population (thesis §3.4.1, Eqs. 3.7-3.13 with
// errata E3) and its description length (§3.4.2-3.4.3, Eqs. 3.15-3.19 in the well-posed forms
// of errata E1 and E2).

#include <Eigen/Core>

namespace tubular::shape
{

/// A landmark matrix: one column per subject, rows x1 y1 z1 x2 y2 z2 ... (3 n_p rows, Eq. 3.7).
using LandmarkMatrix = Eigen::MatrixXd;

/// The n_s - 1 mode variances lambda_k of the 3 n_p-dimensional landmark covariance, largest
/// first, from the small n_s x n_s matrix D = Xc^T Xc / (n_s - 1) (Eq. 3.11).
Eigen::VectorXd modeVariances(const LandmarkMatrix& X);

struct DescriptionLength
{
  double value = 0.0;
  /// lambda_k, largest first (mm^2, of the 3 n_p-vector).
  Eigen::VectorXd variances;
  /// lambda_k / n_p (mm^2 per landmark, errata E2).
  Eigen::VectorXd variancesPerLandmark;
  int modesAboveCutoff = 0;
};

/// mu of Eq. 3.15 on the per-landmark variances lambda_k / n_p with the cut-off `cutoff` in mm^2
/// (errata E2; natural logarithm), and with `gradient` d mu / d X in the form of errata E1:
/// (2 / (n_s - 1)) Xc Q_r W Q_r^T, w_k = 1 / lambda_k above the cut-off and 1 / lambda_c below.
/// Scratch matrices that repeated evaluations reuse (large ones cost page faults when fresh).
struct DescriptionLengthWorkspace
{
  Eigen::MatrixXd centred;
};

DescriptionLength descriptionLength(const LandmarkMatrix& X, double cutoff,
                                    Eigen::MatrixXd* gradient = nullptr,
                                    DescriptionLengthWorkspace* workspace = nullptr);

/// mu of a landmark matrix X from its Gram matrix X^T X (n_s x n_s, X need not be centred) and
/// its landmark count n_p, as descriptionLength(). With `weights`, the n_s x n_s matrix M with
/// d mu / d X = X M. For a population where one column moves and the others are fixed, the Gram
/// matrix is updated in O(n_p n_s) per evaluation instead of O(n_p n_s^2).
DescriptionLength descriptionLengthOfGram(const Eigen::MatrixXd& gram, int landmarks, double cutoff,
                                          Eigen::MatrixXd* weights = nullptr);

/// The model of Eqs. 3.8-3.13: mean, modes P_m = Xc Q_m S_m^-1 / sqrt(n_s - 1) (errata E3) for the
/// modes with a variance above `relativeTolerance` times the largest, and each subject's
/// coefficients b = P_m^T (x - mean).
struct PointDistributionModel
{
  Eigen::VectorXd mean;         // 3 n_p
  Eigen::MatrixXd modes;        // 3 n_p x m, orthonormal columns
  Eigen::VectorXd variances;    // m, largest first
  Eigen::MatrixXd coefficients; // n_s x m, mm
  double totalVariance = 0.0;   // trace of the covariance
};

PointDistributionModel buildPointDistributionModel(const LandmarkMatrix& X,
                                                   double relativeTolerance = 1e-12);

} // namespace tubular::shape
