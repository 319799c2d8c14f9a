#include "Parameterization/ConformalCylindrical.h"

#include "Core/Errors.h"
#include "Parameterization/ConstrainedLaplacianSolver.h"
#include "Parameterization/CotangentLaplacian.h"
#include "Parameterization/SeamPath.h"

#include <cmath>
#include <future>

namespace tubular
{

namespace
{

void checkPins(const std::vector<ParameterPin>& pins, int vertexCount)
{
  for (size_t i = 0; i < pins.size(); ++i)
  {
    const ParameterPin& pin = pins[i];
    if (pin.vertex < 0 || pin.vertex >= vertexCount)
    {
      throw InvalidInputError("pin " + std::to_string(i) + " refers to vertex " +
                              std::to_string(pin.vertex) + " but the tube has " +
                              std::to_string(vertexCount) + " vertices");
    }
    if (!std::isfinite(pin.angle) || !std::isfinite(pin.axial))
    {
      throw InvalidInputError("pin " + std::to_string(i) + " has a non-finite position");
    }
    for (size_t j = 0; j < i; ++j)
    {
      if (pins[j].vertex == pin.vertex)
      {
        throw InvalidInputError("vertex " + std::to_string(pin.vertex) + " is pinned twice");
      }
    }
  }
}

} // namespace

CylindricalMap conformalCylindricalMap(const TriangleMesh& mesh, const TubeEnds& ends,
                                       const ConformalOptions& options)
{
  const ProgressRange progress(options.progress, 0.0, 1.0);
  const int n = mesh.vertexCount();
  checkPins(options.pins, n);

  progress.report(0.0, "assembling the cotangent Laplacian");
  const MeshConnectivity c = buildConnectivity(mesh);
  const CornerWeights weights = halfCotangents(mesh);
  const Eigen::SparseMatrix<double> L = cotangentStiffness(mesh, c, weights);

  // Axial coordinate: u1 = h * phi + w, phi = 0 / 1 on the ends and 0 at pins, w = 0 on the
  // ends and the pinned values at pins. Minimizing E_D(u1) - 2*pi*h over h gives
  // h * phi^T L phi + phi^T L w = 2*pi.
  std::vector<char> axialFixed(n, 0);
  Eigen::VectorXd phiValues = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd pinValues = Eigen::VectorXd::Zero(n);
  for (int v : ends.first)
  {
    axialFixed[v] = 1;
  }
  for (int v : ends.second)
  {
    axialFixed[v] = 1;
    phiValues[v] = 1.0;
  }
  for (const ParameterPin& pin : options.pins)
  {
    if (axialFixed[pin.vertex])
    {
      throw InvalidInputError("pinned vertex " + std::to_string(pin.vertex) +
                              " lies on an end of the tube, whose axial coordinate is fixed");
    }
    axialFixed[pin.vertex] = 1;
    pinValues[pin.vertex] = pin.axial;
  }
  // Angle: harmonic with the 2*pi jump across the seam and natural conditions at both ends.
  const Seam seam = shortestSeam(mesh, c, ends, options.seamStartVertex);
  const Eigen::VectorXd b = periodicRightHandSide(mesh, weights, seam.periods, kTwoPi);
  std::vector<char> angleFixed(n, 0);
  angleFixed[seam.path.front()] = 1;

  // The two systems differ in their prescribed entries, so each needs its own factorization:
  // they run at once, one per core (each with a single-threaded BLAS, which on two cores is
  // faster than running them one after the other with two threads each).
  progress.report(0.1, "solving for the axial coordinate and the angle");
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  ConstrainedLaplacianSolver axialSolver(L), angleSolver(L);
  Eigen::VectorXd phi, w, angle;
  {
    const SingleThreadedBlas oneThreadEach;
    auto angleWork = std::async(std::launch::async,
                                [&]
                                {
                                  angleSolver.factorize(angleFixed);
                                  angle = angleSolver.solve(b, zero);
                                });
    try
    {
      axialSolver.factorize(axialFixed);
      phi = axialSolver.solve(zero, phiValues);
      if (!options.pins.empty())
      {
        w = axialSolver.solve(zero, pinValues);
      }
    }
    catch (...)
    {
      angleWork.wait();
      throw;
    }
    angleWork.get();
  }
  const double flux = symmetricProduct(L, phi, phi);
  Eigen::VectorXd axial = phi;
  double h = kTwoPi / flux;
  if (!options.pins.empty())
  {
    h = (kTwoPi - symmetricProduct(L, phi, w)) / flux;
    axial = h * phi + w;
  }
  else
  {
    axial *= h;
  }
  if (!(h > 0.0) || !std::isfinite(h))
  {
    throw SolverError("the optimal cylinder length came out as " + std::to_string(h) +
                      "; check the pinned axial positions");
  }
  if (!options.pins.empty())
  {
    // Pinned angles take the branch nearest the unpinned map, relative to the first pin.
    progress.report(0.8, "solving for the pinned angle");
    std::vector<char> fixed(n, 0);
    Eigen::VectorXd values = Eigen::VectorXd::Zero(n);
    const ParameterPin& reference = options.pins.front();
    for (const ParameterPin& pin : options.pins)
    {
      const double free = angle[pin.vertex] - angle[reference.vertex];
      const double asked = pin.angle - reference.angle;
      const double branch = std::round((free - asked) / kTwoPi);
      fixed[pin.vertex] = 1;
      values[pin.vertex] = pin.angle + kTwoPi * branch;
    }
    angleSolver.factorize(fixed);
    angle = angleSolver.solve(b, values);
  }

  CylindricalMap map;
  map.method = "conformal";
  map.length = h;
  map.uv.resize(n, 2);
  for (int v = 0; v < n; ++v)
  {
    map.uv(v, 0) = wrapAngle(angle[v]);
    map.uv(v, 1) = axial[v];
  }
  progress.report(1.0, "conformal map done");
  return map;
}

} // namespace tubular
