#include "Shape/ShapeModel.h"

#include "Core/Errors.h"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <string>

namespace tubular::shape
{

namespace
{

struct CentredEigen
{
  Eigen::MatrixXd ownCentred;
  Eigen::MatrixXd* workspace = nullptr; // when set, the centred matrix lives there
  Eigen::MatrixXd& Xc() { return workspace ? *workspace : ownCentred; }
  Eigen::VectorXd values;  // descending, n_s - 1 of them
  Eigen::MatrixXd vectors; // n_s x (n_s - 1), matching columns
};

void centredEigen(const LandmarkMatrix& X, CentredEigen& out)
{
  const Eigen::Index ns = X.cols();
  if (ns < 2 || X.rows() < 3 || X.rows() % 3 != 0)
  {
    throw InvalidInputError("a shape model needs at least 2 subjects and 3 coordinates per "
                            "landmark (got a " +
                            std::to_string(X.rows()) + " x " + std::to_string(ns) + " matrix)");
  }
  if (!X.allFinite())
  {
    throw InvalidInputError("the landmark matrix holds non-finite coordinates");
  }
  Eigen::MatrixXd& Xc = out.Xc();
  Xc.resize(X.rows(), X.cols());
  Xc = X.colwise() - X.rowwise().mean();
  const Eigen::MatrixXd D = (Xc.transpose() * Xc) / static_cast<double>(ns - 1);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(D);
  // Ascending order: the last n_s - 1 are the model's (the smallest is the centring's zero).
  out.values.resize(ns - 1);
  out.vectors.resize(ns, ns - 1);
  for (Eigen::Index k = 0; k < ns - 1; ++k)
  {
    out.values(k) = std::max(0.0, eigen.eigenvalues()(ns - 1 - k));
    out.vectors.col(k) = eigen.eigenvectors().col(ns - 1 - k);
  }
}

CentredEigen centredEigen(const LandmarkMatrix& X)
{
  CentredEigen out;
  centredEigen(X, out);
  return out;
}

} // namespace

Eigen::VectorXd modeVariances(const LandmarkMatrix& X)
{
  return centredEigen(X).values;
}

namespace
{

void checkCutoff(double cutoff)
{
  if (!(cutoff > 0.0) || !std::isfinite(cutoff))
  {
    throw InvalidInputError("the description length's cut-off must be a positive variance in "
                            "mm^2");
  }
}

// Eq. 3.15 on the eigenvalues (errata E2), and the weights w_k of errata E1.
DescriptionLength descriptionLengthOfVariances(const Eigen::VectorXd& values, double landmarks,
                                               double cutoff, Eigen::VectorXd& weights)
{
  DescriptionLength out;
  out.variances = values;
  out.variancesPerLandmark = values / landmarks;
  weights.resize(values.size());
  const double lambdaCut = cutoff * landmarks;
  for (Eigen::Index k = 0; k < values.size(); ++k)
  {
    const double perLandmark = out.variancesPerLandmark(k);
    if (perLandmark >= cutoff)
    {
      out.value += 1.0 + std::log(perLandmark / cutoff);
      weights(k) = 1.0 / values(k);
      ++out.modesAboveCutoff;
    }
    else
    {
      out.value += perLandmark / cutoff;
      weights(k) = 1.0 / lambdaCut;
    }
  }
  return out;
}

} // namespace

DescriptionLength descriptionLength(const LandmarkMatrix& X, double cutoff,
                                    Eigen::MatrixXd* gradient,
                                    DescriptionLengthWorkspace* workspace)
{
  checkCutoff(cutoff);
  CentredEigen e;
  if (workspace)
  {
    e.workspace = &workspace->centred;
  }
  centredEigen(X, e);
  const double ns = static_cast<double>(X.cols());
  Eigen::VectorXd weights;
  DescriptionLength out =
      descriptionLengthOfVariances(e.values, static_cast<double>(X.rows() / 3), cutoff, weights);
  if (gradient)
  {
    // Errata E1: d mu / dX = (2 / (n_s - 1)) Xc Q_r W Q_r^T (the centring is already included).
    const Eigen::MatrixXd M =
        (2.0 / (ns - 1.0)) * (e.vectors * weights.asDiagonal() * e.vectors.transpose());
    gradient->resize(X.rows(), X.cols());
    gradient->noalias() = e.Xc() * M;
  }
  return out;
}

DescriptionLength descriptionLengthOfGram(const Eigen::MatrixXd& gram, int landmarks, double cutoff,
                                          Eigen::MatrixXd* weights)
{
  checkCutoff(cutoff);
  const Eigen::Index ns = gram.rows();
  if (ns < 2 || gram.cols() != ns || landmarks < 1)
  {
    throw InvalidInputError("a description length needs at least 2 subjects and 1 landmark");
  }
  if (!gram.allFinite())
  {
    throw InvalidInputError("the landmark matrix holds non-finite coordinates");
  }
  // D = H G H / (n_s - 1), H = I - 1 1^T / n_s: the Gram matrix of the centred columns.
  const Eigen::MatrixXd H = Eigen::MatrixXd::Identity(ns, ns) -
                            Eigen::MatrixXd::Constant(ns, ns, 1.0 / static_cast<double>(ns));
  const Eigen::MatrixXd D = H * gram * H / static_cast<double>(ns - 1);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(D);
  Eigen::VectorXd values(ns - 1);
  Eigen::MatrixXd vectors(ns, ns - 1);
  for (Eigen::Index k = 0; k < ns - 1; ++k)
  {
    values(k) = std::max(0.0, eigen.eigenvalues()(ns - 1 - k));
    vectors.col(k) = eigen.eigenvectors().col(ns - 1 - k);
  }
  Eigen::VectorXd w;
  DescriptionLength out =
      descriptionLengthOfVariances(values, static_cast<double>(landmarks), cutoff, w);
  if (weights)
  {
    // Errata E1 with Xc = X H: d mu / dX = X H (2 / (n_s - 1)) Q_r W Q_r^T.
    *weights = H * ((2.0 / static_cast<double>(ns - 1)) *
                    (vectors * w.asDiagonal() * vectors.transpose()));
  }
  return out;
}

PointDistributionModel buildPointDistributionModel(const LandmarkMatrix& X,
                                                   double relativeTolerance)
{
  CentredEigen e = centredEigen(X);
  const double ns = static_cast<double>(X.cols());
  PointDistributionModel model;
  model.mean = X.rowwise().mean();
  model.totalVariance = e.values.sum();
  Eigen::Index m = 0;
  const double largest = e.values.size() ? e.values(0) : 0.0;
  while (m < e.values.size() && e.values(m) > relativeTolerance * largest && e.values(m) > 0.0)
  {
    ++m;
  }
  model.variances = e.values.head(m);
  model.modes.resize(X.rows(), m);
  for (Eigen::Index k = 0; k < m; ++k)
  {
    // Errata E3: P_m = Xc Q_m Sigma_m^-1 / sqrt(n_s - 1).
    model.modes.col(k) = e.Xc() * e.vectors.col(k) / std::sqrt(e.values(k) * (ns - 1.0));
    model.modes.col(k).normalize();
    // A sign for every mode that does not depend on the eigen solver: its largest entry is
    // positive.
    Eigen::Index largestEntry = 0;
    model.modes.col(k).cwiseAbs().maxCoeff(&largestEntry);
    if (model.modes(largestEntry, k) < 0.0)
    {
      model.modes.col(k) = -model.modes.col(k);
    }
  }
  model.coefficients = e.Xc().transpose() * model.modes;
  return model;
}

} // namespace tubular::shape
