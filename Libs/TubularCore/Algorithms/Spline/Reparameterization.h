#pragma once

// B-spline reparameterizations of the cylinder (thesis §3.6, Eqs. 3.30-3.36, appendix A, with
// errata E4-E6 and E8): rho(u) = u + sum_ij beta(u/D - ij) delta_ij, the displacements tied so
// that rho is periodic and C1 across the seam (Eq. 3.31) and maps each end circle to itself
// (Eq. 3.32 as errata E4 corrects it), on grids that nest from one level to the next (E6), with
// the Dirichlet energy of the displacement in the Gram-matrix form of E8.

#include <Eigen/Core>

namespace tubular::spline
{

/// Displacements on every knot of the grid, tied or not: row i = 0 .. around - 1 (the periodic
/// copies i = -1, around, around + 1 are rows around - 1, 0, 1), column j + 1 for
/// j = -1 .. along.
struct Displacement
{
  Eigen::MatrixXd angle;
  Eigen::MatrixXd axial;
};

/// The mapped point and the Jacobian d rho / du.
struct MappedPoint
{
  Eigen::Vector2d value;    // (angle, not wrapped; axial)
  Eigen::Matrix2d jacobian; // rows: angle, axial; columns: d/du0, d/du1
};

/// A knot grid of the cylinder [0, 2 pi) x [0, h] with its Gram matrices.
class ReparameterizationGrid
{
public:
  /// `around` >= 3 knots around, `along` >= 2 knots on [0, h] (spacing h / (along - 1)).
  ReparameterizationGrid(int around, int along, double length);

  /// The grid of level L >= 1 (errata E6): 3 * 2^(L-1) knots around and
  /// 2^(L-1) * max(1, round(3 h / 2 pi)) + 1 along, so that level L + 1 = refined(level L).
  static ReparameterizationGrid forLevel(int level, double length);
  /// The grid with half the spacing in both directions.
  ReparameterizationGrid refined() const;

  int around() const { return around_; }
  int along() const { return along_; }
  double length() const { return length_; }
  double angleSpacing() const { return spacing_[0]; }
  double axialSpacing() const { return spacing_[1]; }

  /// Free parameters: the angular displacement of every knot (all rows, so the ends slide
  /// along their circles), then the axial displacement of the rows j = 1 .. along - 2.
  int angleParameterCount() const { return around_ * (along_ + 2); }
  int axialParameterCount() const { return around_ * (along_ > 2 ? along_ - 2 : 0); }
  int parameterCount() const { return angleParameterCount() + axialParameterCount(); }

  /// Free parameters -> displacement of every knot (T of errata E8): delta(1)_{i,0} = 0,
  /// delta(1)_{i,-1} = -delta(1)_{i,1}, delta(1)_{i,along-1} = 0,
  /// delta(1)_{i,along} = -delta(1)_{i,along-2}.
  Displacement expand(const Eigen::VectorXd& parameters) const;
  /// T^T: a gradient with respect to every knot's displacement -> one with respect to the free
  /// parameters (copies summed, the reflected rows subtracted).
  Eigen::VectorXd pullBack(const Displacement& gradient) const;
  /// The free parameters of a displacement that satisfies the ties.
  Eigen::VectorXd restrict(const Displacement& displacement) const;

  /// rho(u) and its Jacobian.
  MappedPoint map(const Displacement& displacement, double angle, double axial) const;
  /// Adds (d rho(u) / d parameters)^T g to `gradient` (size parameterCount()).
  void addParameterGradient(double angle, double axial, const Eigen::Vector2d& g,
                            Eigen::VectorXd& gradient) const;

  /// Dirichlet energy of the displacement field over the cylinder (Eq. 3.34 in the form of
  /// errata E8); with `gradient`, also its gradient with respect to the free parameters.
  double dirichletEnergy(const Eigen::VectorXd& parameters,
                         Eigen::VectorXd* gradient = nullptr) const;

  /// The same displacement field on refined() (Lane-Riesenfeld subdivision; exact).
  Eigen::VectorXd refine(const Eigen::VectorXd& parameters) const;

  /// The smallest det(d rho / du) over a grid of samplesAround x samplesAlong cell centres.
  double minimumJacobianDeterminant(const Displacement& displacement, int samplesAround,
                                    int samplesAlong) const;

private:
  int around_, along_;
  double length_;
  double spacing_[2];
  // Gram matrices (errata E8): angle direction periodic (around x around), axial direction over
  // [0, h] ((along + 2) squared); "Derivative" ones of beta' beta'.
  Eigen::MatrixXd angleGram_, angleDerivativeGram_, axialGram_, axialDerivativeGram_;
};

} // namespace tubular::spline
