#include "Parameterization/ConformalCylindrical.h"

#include "Core/Errors.h"
#include "Parameterization/ConstrainedLaplacianSolver.h"
#include "Parameterization/CotangentLaplacian.h"
#include "Parameterization/SeamPath.h"

#include <cmath>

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
  progress.report(0.1, "analysing the sparse pattern");
  ConstrainedLaplacianSolver solver(L);

  // Axial coordinate: u1 = h * phi + w, phi = 0 / 1 on the ends and 0 at pins, w = 0 on the
  // ends and the pinned values at pins. Minimizing E_D(u1) - 2*pi*h over h gives
  // h * phi^T L phi + phi^T L w = 2*pi.
  progress.report(0.35, "solving for the axial coordinate");
  std::vector<char> fixed(n, 0);
  Eigen::VectorXd phiValues = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd pinValues = Eigen::VectorXd::Zero(n);
  for (int v : ends.first)
  {
    fixed[v] = 1;
  }
  for (int v : ends.second)
  {
    fixed[v] = 1;
    phiValues[v] = 1.0;
  }
  for (const ParameterPin& pin : options.pins)
  {
    if (fixed[pin.vertex])
    {
      throw InvalidInputError("pinned vertex " + std::to_string(pin.vertex) +
                              " lies on an end of the tube, whose axial coordinate is fixed");
    }
    fixed[pin.vertex] = 1;
    pinValues[pin.vertex] = pin.axial;
  }
  solver.factorize(fixed);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  const Eigen::VectorXd phi = solver.solve(zero, phiValues);
  const double flux = symmetricProduct(L, phi, phi);
  Eigen::VectorXd axial = phi;
  double h = kTwoPi / flux;
  if (!options.pins.empty())
  {
    const Eigen::VectorXd w = solver.solve(zero, pinValues);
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

  // Angle: harmonic with the 2*pi jump across the seam and natural conditions at both ends.
  progress.report(0.6, "solving for the angle");
  const Seam seam = shortestSeam(mesh, c, ends, options.seamStartVertex);
  const Eigen::VectorXd b = periodicRightHandSide(mesh, weights, seam.periods, kTwoPi);
  std::fill(fixed.begin(), fixed.end(), 0);
  fixed[seam.path.front()] = 1;
  solver.factorize(fixed);
  Eigen::VectorXd angle = solver.solve(b, zero);
  if (!options.pins.empty())
  {
    // Pinned angles take the branch nearest the unpinned map, relative to the first pin.
    progress.report(0.8, "solving for the pinned angle");
    std::fill(fixed.begin(), fixed.end(), 0);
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
    solver.factorize(fixed);
    angle = solver.solve(b, values);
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
