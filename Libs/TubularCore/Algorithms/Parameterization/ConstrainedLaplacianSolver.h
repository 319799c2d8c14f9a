#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <memory>
#include <vector>

namespace tubular
{

/// Solves L x = b where some entries of x are prescribed (Dirichlet conditions), for a
/// symmetric matrix L stored as its lower triangle. The sparsity pattern is analysed once, in
/// the constructor; every factorize() for a new set of prescribed entries reuses that analysis
/// (prescribed rows and columns keep their pattern with zero values and a unit diagonal), so
/// several boundary-value problems on one mesh cost one symbolic analysis.
class ConstrainedLaplacianSolver
{
public:
  /// `lower` must stay alive and unchanged while the solver is used.
  explicit ConstrainedLaplacianSolver(const Eigen::SparseMatrix<double>& lower);
  ~ConstrainedLaplacianSolver();
  ConstrainedLaplacianSolver(const ConstrainedLaplacianSolver&) = delete;
  ConstrainedLaplacianSolver& operator=(const ConstrainedLaplacianSolver&) = delete;

  /// Factorizes L with the entries where fixed[i] != 0 prescribed. Throws SolverError when the
  /// reduced matrix is not positive definite (for a connected mesh: no entry prescribed).
  void factorize(const std::vector<char>& fixed);

  /// Returns x with x[i] = values[i] where fixed, and L x = b on the other rows.
  Eigen::VectorXd solve(const Eigen::VectorXd& b, const Eigen::VectorXd& values) const;

private:
  struct Factorization;
  const Eigen::SparseMatrix<double>& lower_;
  std::vector<char> fixed_;
  std::unique_ptr<Factorization> factorization_;
};

/// While it lives, the BLAS under the sparse factorizations runs on the calling thread only
/// (OpenBLAS: its thread count is set to 1 and restored after), so that factorizations on
/// several threads do not compete for the cores. Without OpenBLAS it does nothing.
class SingleThreadedBlas
{
public:
  SingleThreadedBlas();
  ~SingleThreadedBlas();
  SingleThreadedBlas(const SingleThreadedBlas&) = delete;
  SingleThreadedBlas& operator=(const SingleThreadedBlas&) = delete;

private:
  int previous_ = 0;
};

} // namespace tubular
