#pragma once

// Minimization by L-BFGS from LBFGS++ (Debian's liblbfgspp-dev), kept safe: a line search that
// throws leaves its rejected trial point in x, so the best point seen is kept and restored.

#include <Eigen/Core>

#include <functional>
#include <string>

namespace tubular::shape
{

/// f(x, gradient) -> value; +infinity rejects x (the line search then shrinks its step).
using Objective = std::function<double(const Eigen::VectorXd& x, Eigen::VectorXd& gradient)>;

struct MinimizerSettings
{
  int maxIterations = 500;
  /// Stop when |g| <= gradientTolerance (absolute, as the thesis' tolerances of §3.7.3).
  double gradientTolerance = 1e-6;
  /// Stop when the value fell by less than this (relative) over `past` iterations.
  double relativeDecrease = 1e-7;
  int past = 5;
  int memory = 8;
  /// Called after each evaluation; return false to stop (cancel).
  std::function<bool()> keepGoing;
};

struct MinimizerResult
{
  double value = 0.0;
  double initialValue = 0.0;
  double gradientNorm = 0.0;
  int iterations = 0;
  int evaluations = 0;
  /// Why it stopped: "converged", "line search: ..." (the best point is kept), "cancelled".
  std::string stop;
  bool cancelled = false;
};

/// Minimizes from x (replaced by the best point found). Throws SolverError when f is not finite
/// at the start.
MinimizerResult minimize(const Objective& f, Eigen::VectorXd& x,
                         const MinimizerSettings& settings = {});

} // namespace tubular::shape
