#include "Shape/Minimizer.h"

#include "Core/Errors.h"

#include <LBFGS.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace tubular::shape
{

namespace
{

struct Cancelled
{
};

} // namespace

MinimizerResult minimize(const Objective& f, Eigen::VectorXd& x, const MinimizerSettings& settings)
{
  MinimizerResult result;
  Eigen::VectorXd best = x;
  double bestValue = std::numeric_limits<double>::infinity();
  double bestGradientNorm = 0.0;
  int improvements = 0;
  const auto tracked = [&](const Eigen::VectorXd& point, Eigen::VectorXd& gradient)
  {
    gradient.resize(point.size());
    const double value = f(point, gradient);
    ++result.evaluations;
    if (std::isfinite(value) && value < bestValue && gradient.allFinite())
    {
      bestValue = value;
      best = point;
      bestGradientNorm = gradient.norm();
      ++improvements;
    }
    if (settings.keepGoing && !settings.keepGoing())
    {
      throw Cancelled{};
    }
    return std::isfinite(value) ? value : std::numeric_limits<double>::infinity();
  };
  Eigen::VectorXd g0(x.size());
  result.initialValue = tracked(x, g0);
  if (!std::isfinite(result.initialValue))
  {
    throw SolverError("the objective is not finite at the starting point");
  }
  if (x.size() == 0)
  {
    result.value = result.initialValue;
    result.stop = "converged";
    return result;
  }
  LBFGSpp::LBFGSParam<double> param;
  param.m = settings.memory;
  param.epsilon = settings.gradientTolerance;
  param.epsilon_rel = 0.0;
  param.past = settings.past;
  param.delta = settings.relativeDecrease;
  param.max_iterations = settings.maxIterations;
  param.max_linesearch = 40;
  param.linesearch = LBFGSpp::LBFGS_LINESEARCH_BACKTRACKING_STRONG_WOLFE;
  LBFGSpp::LBFGSSolver<double> solver(param);
  double value = result.initialValue;
  try
  {
    result.iterations = solver.minimize(tracked, x, value);
    // LBFGS++ returns at the gradient tolerance, at a too small relative decrease over `past`
    // iterations, or at the iteration limit; say which.
    result.stop = result.iterations >= settings.maxIterations      ? "iteration limit"
                  : bestGradientNorm <= settings.gradientTolerance ? "converged"
                                                                   : "small decrease";
  }
  catch (const Cancelled&)
  {
    result.stop = "cancelled";
    result.cancelled = true;
  }
  catch (const std::exception& error)
  {
    // LBFGS++ throws when the line search cannot decrease the objective (a minimum at the
    // numerical precision, or a step blocked by the fold check); x holds the rejected point.
    result.stop = std::string("line search: ") + error.what();
    result.iterations = improvements - 1;
  }
  x = best;
  result.value = bestValue;
  result.gradientNorm = bestGradientNorm;
  return result;
}

} // namespace tubular::shape
