#include "Parameterization/ConstrainedLaplacianSolver.h"

#include "Core/Errors.h"

#include <Eigen/CholmodSupport>

#include <dlfcn.h>

namespace tubular
{

struct ConstrainedLaplacianSolver::Factorization
{
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> cholesky;
  Eigen::SparseMatrix<double> reduced;
};

ConstrainedLaplacianSolver::ConstrainedLaplacianSolver(const Eigen::SparseMatrix<double>& lower)
    : lower_(lower), factorization_(std::make_unique<Factorization>())
{
  factorization_->reduced = lower;
  factorization_->cholesky.analyzePattern(factorization_->reduced);
  if (factorization_->cholesky.info() != Eigen::Success)
  {
    throw SolverError("the sparse Cholesky analysis of the Laplacian failed");
  }
}

ConstrainedLaplacianSolver::~ConstrainedLaplacianSolver() = default;

void ConstrainedLaplacianSolver::factorize(const std::vector<char>& fixed)
{
  fixed_ = fixed;
  Eigen::SparseMatrix<double>& reduced = factorization_->reduced;
  const double* source = lower_.valuePtr();
  double* target = reduced.valuePtr();
  for (int column = 0; column < reduced.outerSize(); ++column)
  {
    for (int p = reduced.outerIndexPtr()[column]; p < reduced.outerIndexPtr()[column + 1]; ++p)
    {
      const int row = reduced.innerIndexPtr()[p];
      if (!fixed[row] && !fixed[column])
      {
        target[p] = source[p];
      }
      else
      {
        target[p] = row == column ? 1.0 : 0.0;
      }
    }
  }
  factorization_->cholesky.factorize(reduced);
  if (factorization_->cholesky.info() != Eigen::Success)
  {
    throw SolverError("the cotangent Laplacian is not positive definite (the mesh may have "
                      "degenerate triangles or a vertex without prescribed neighbours)");
  }
}

Eigen::VectorXd ConstrainedLaplacianSolver::solve(const Eigen::VectorXd& b,
                                                  const Eigen::VectorXd& values) const
{
  // Move the prescribed values to the right-hand side.
  Eigen::VectorXd rhs = b;
  const double* source = lower_.valuePtr();
  for (int column = 0; column < lower_.outerSize(); ++column)
  {
    for (int p = lower_.outerIndexPtr()[column]; p < lower_.outerIndexPtr()[column + 1]; ++p)
    {
      const int row = lower_.innerIndexPtr()[p];
      if (row == column)
      {
        continue;
      }
      if (fixed_[column] && !fixed_[row])
      {
        rhs[row] -= source[p] * values[column];
      }
      else if (fixed_[row] && !fixed_[column])
      {
        rhs[column] -= source[p] * values[row];
      }
    }
  }
  for (int i = 0; i < rhs.size(); ++i)
  {
    if (fixed_[i])
    {
      rhs[i] = values[i];
    }
  }
  Eigen::VectorXd x = factorization_->cholesky.solve(rhs);
  if (factorization_->cholesky.info() != Eigen::Success || !x.allFinite())
  {
    throw SolverError("the sparse solve of the Laplacian system failed");
  }
  for (int i = 0; i < x.size(); ++i)
  {
    if (fixed_[i])
    {
      x[i] = values[i]; // exact, not up to round-off
    }
  }
  return x;
}

namespace
{

// OpenBLAS's thread controls, when OpenBLAS is the BLAS in the process.
using SetThreads = void (*)(int);
using GetThreads = int (*)();

SetThreads openBlasSetThreads()
{
  return reinterpret_cast<SetThreads>(::dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
}

GetThreads openBlasGetThreads()
{
  return reinterpret_cast<GetThreads>(::dlsym(RTLD_DEFAULT, "openblas_get_num_threads"));
}

} // namespace

SingleThreadedBlas::SingleThreadedBlas()
{
  const SetThreads set = openBlasSetThreads();
  const GetThreads get = openBlasGetThreads();
  if (set && get)
  {
    previous_ = get();
    set(1);
  }
}

SingleThreadedBlas::~SingleThreadedBlas()
{
  const SetThreads set = openBlasSetThreads();
  if (set && previous_ > 0)
  {
    set(previous_);
  }
}

} // namespace tubular
