#include "Parameterization/HakerCylindrical.h"

#include "Core/Errors.h"
#include "Mesh/DescentLine.h"
#include "Mesh/MeshConnectivity.h"
#include "Mesh/PathInsertion.h"
#include "Parameterization/ConstrainedLaplacianSolver.h"
#include "Parameterization/CotangentLaplacian.h"
#include "Parameterization/SeamPath.h"

#include <Eigen/Geometry>

#include <algorithm>

namespace tubular
{

namespace
{

// phi harmonic with 0 on the first end and 1 on the second.
Eigen::VectorXd axialHarmonic(const TriangleMesh& mesh, const TubeEnds& ends,
                              const Eigen::SparseMatrix<double>& L)
{
  std::vector<char> fixed(mesh.vertexCount(), 0);
  Eigen::VectorXd values = Eigen::VectorXd::Zero(mesh.vertexCount());
  for (int v : ends.first)
  {
    fixed[v] = 1;
  }
  for (int v : ends.second)
  {
    fixed[v] = 1;
    values[v] = 1.0;
  }
  ConstrainedLaplacianSolver solver(L);
  solver.factorize(fixed);
  return solver.solve(Eigen::VectorXd::Zero(mesh.vertexCount()), values);
}

// Outward flux of grad(phi) through each edge of a boundary loop (edge i joins loop[i] and
// loop[i+1]), computed on the one face of each boundary edge.
std::vector<double> boundaryFluxes(const TriangleMesh& mesh, const MeshConnectivity& c,
                                   const Eigen::VectorXd& phi, const std::vector<int>& loop)
{
  std::vector<double> fluxes(loop.size());
  for (size_t i = 0; i < loop.size(); ++i)
  {
    const int a = loop[i], b = loop[(i + 1) % loop.size()];
    const int e = c.findEdge(a, b);
    const int f = c.edgeFaces[e][0];
    int o = -1;
    for (int k = 0; k < 3; ++k)
    {
      if (mesh.F(f, k) != a && mesh.F(f, k) != b)
      {
        o = mesh.F(f, k);
      }
    }
    const Eigen::Vector3d xa = mesh.V.row(a), xb = mesh.V.row(b), xo = mesh.V.row(o);
    const Eigen::Vector3d edge = xb - xa;
    Eigen::Vector3d outward = xa - xo;
    outward -= outward.dot(edge) / edge.squaredNorm() * edge;
    fluxes[i] = faceGradient(mesh, phi, f).dot(outward.normalized()) * edge.norm();
  }
  return fluxes;
}

// Rotates a loop so that it starts at vertex v.
std::vector<int> loopStartingAt(const std::vector<int>& loop, int v)
{
  std::vector<int> rotated = loop;
  const auto it = std::find(rotated.begin(), rotated.end(), v);
  if (it == rotated.end())
  {
    throw SolverError("the cut of the Haker map does not end on the tube boundary");
  }
  std::rotate(rotated.begin(), it, rotated.end());
  return rotated;
}

} // namespace

CylindricalMap hakerCylindricalMap(const TriangleMesh& mesh, const TubeEnds& ends,
                                   const HakerOptions& options)
{
  const ProgressRange progress(options.progress, 0.0, 1.0);
  progress.report(0.0, "solving for the axial harmonic function");
  const MeshConnectivity c = buildConnectivity(mesh);
  const Eigen::SparseMatrix<double> L = cotangentStiffness(mesh, c, halfCotangents(mesh));
  const Eigen::VectorXd phi = axialHarmonic(mesh, ends, L);

  // Cut along the descent line from the second end to the first.
  progress.report(0.3, "tracing the cut");
  std::vector<char> onFirst(mesh.vertexCount(), 0), onSecond(mesh.vertexCount(), 0);
  for (int v : ends.first)
  {
    onFirst[v] = 1;
  }
  for (int v : ends.second)
  {
    onSecond[v] = 1;
  }
  std::vector<SurfacePoint> line =
      traceDescentLine(mesh, c, phi, ends.second.front(), onFirst, onSecond);
  std::reverse(line.begin(), line.end());
  const PathInsertion cut = insertPath(mesh, c, line);
  const TriangleMesh& refined = cut.mesh;
  const MeshConnectivity rc = buildConnectivity(refined);
  const TubeEnds refinedEnds = tubeEndsContaining(refined, rc, ends.first.front());

  progress.report(0.45, "solving on the cut surface");
  const CornerWeights weights = halfCotangents(refined);
  const Eigen::SparseMatrix<double> RL = cotangentStiffness(refined, rc, weights);
  const Eigen::VectorXd refinedPhi = axialHarmonic(refined, refinedEnds, RL);
  const Seam seam = seamAlongPath(refined, rc, refinedEnds, cut.path);

  // Angles along both ends from the cumulative normal flux, scaled to a full turn.
  const int n = refined.vertexCount();
  std::vector<char> fixed(n, 0);
  Eigen::VectorXd values = Eigen::VectorXd::Zero(n);
  double secondEndFlux = 0.0;
  for (int end = 0; end < 2; ++end)
  {
    const std::vector<int>& loop = end == 0 ? refinedEnds.first : refinedEnds.second;
    const std::vector<int> ordered =
        loopStartingAt(loop, end == 0 ? seam.path.front() : seam.path.back());
    const std::vector<double> fluxes = boundaryFluxes(refined, rc, refinedPhi, ordered);
    double total = 0.0;
    for (double flux : fluxes)
    {
      total += flux;
    }
    if (end == 1)
    {
      secondEndFlux = total;
    }
    double cumulative = 0.0;
    for (size_t i = 0; i < ordered.size(); ++i)
    {
      fixed[ordered[i]] = 1;
      values[ordered[i]] = kTwoPi * cumulative / total;
      cumulative += fluxes[i];
    }
  }
  for (int v : seam.path)
  {
    fixed[v] = 1;
    values[v] = 0.0;
  }
  progress.report(0.7, "solving for the angle");
  ConstrainedLaplacianSolver solver(RL);
  solver.factorize(fixed);
  const Eigen::VectorXd angle =
      solver.solve(periodicRightHandSide(refined, weights, seam.periods, kTwoPi), values);
  if (!(secondEndFlux > 0.0))
  {
    throw SolverError("the flux of the axial function through the second end is not positive");
  }

  CylindricalMap map;
  map.method = "haker";
  map.length = kTwoPi / secondEndFlux;
  map.uv.resize(mesh.vertexCount(), 2);
  for (int v = 0; v < mesh.vertexCount(); ++v)
  {
    map.uv(v, 0) = wrapAngle(angle[v]);
    map.uv(v, 1) = map.length * refinedPhi[v];
  }
  progress.report(1.0, "Haker map done");
  return map;
}

} // namespace tubular
