// Benchmark: conformal map of the colon phantom at 650,000 vertices (1.3 M triangles), against
// one sparse Cholesky factorization and solve of the same mesh's cotangent Laplacian measured
// in the same run. Targets: ratio <= 2.5, peak memory <= 3 GB.
#include "BenchmarkSupport.h"
#include "Mesh/MeshConnectivity.h"
#include "Mesh/TubePreparation.h"
#include "Parameterization/ConformalCylindrical.h"
#include "Parameterization/ConstrainedLaplacianSolver.h"
#include "Parameterization/CotangentLaplacian.h"
#include "Parameterization/Distortion.h"
#include "Phantoms/TubePhantoms.h"

#include <cstdio>
#include <cstdlib>

using namespace tubular;
using tubular::benchmark::peakMemoryGB;
using tubular::benchmark::Stopwatch;

int main(int argc, char** argv)
{
  phantoms::ColonSpec spec;
  spec.vertexCount = argc > 1 ? std::atoi(argv[1]) : 650000;
  Stopwatch phantomTime;
  const phantoms::ColonPhantom colon = phantoms::colonPhantom(spec);
  std::printf("colon phantom: %d vertices, %d triangles (built in %.2f s)\n",
              colon.mesh.vertexCount(), colon.mesh.faceCount(), phantomTime.seconds());

  Stopwatch preparationTime;
  const PreparedTube tube = prepareTube(colon.mesh);
  const double preparation = preparationTime.seconds();

  // Reference: one factorization and solve of the Dirichlet cotangent Laplacian (its assembly
  // timed apart and not counted in the reference).
  Stopwatch assemblyTime;
  const MeshConnectivity c = buildConnectivity(tube.mesh);
  const Eigen::SparseMatrix<double> L = cotangentStiffness(tube.mesh, c, halfCotangents(tube.mesh));
  std::vector<char> fixed(tube.mesh.vertexCount(), 0);
  Eigen::VectorXd values = Eigen::VectorXd::Zero(tube.mesh.vertexCount());
  for (int v : tube.ends.first)
  {
    fixed[v] = 1;
  }
  for (int v : tube.ends.second)
  {
    fixed[v] = 1;
    values[v] = 1.0;
  }
  const double assembly = assemblyTime.seconds();
  Stopwatch referenceTime;
  {
    ConstrainedLaplacianSolver solver(L);
    solver.factorize(fixed);
    const Eigen::VectorXd phi =
        solver.solve(Eigen::VectorXd::Zero(tube.mesh.vertexCount()), values);
    std::printf("reference check: phi in [%.3f, %.3f]\n", phi.minCoeff(), phi.maxCoeff());
  }
  const double reference = referenceTime.seconds();

  Stopwatch conformalTime;
  const CylindricalMap map = conformalCylindricalMap(tube.mesh, tube.ends);
  const double conformal = conformalTime.seconds();

  Stopwatch distortionTime;
  const DistortionReport distortion = measureDistortion(tube.mesh, map);
  const double measuring = distortionTime.seconds();

  std::printf("\n%-46s %9s\n", "stage", "seconds");
  std::printf("%-46s %9.2f\n", "tube preparation (topology, orientation, ears)", preparation);
  std::printf("%-46s %9.2f\n", "Laplacian assembly (not in the reference)", assembly);
  std::printf("%-46s %9.2f\n", "reference: Cholesky factorization + solve", reference);
  std::printf("%-46s %9.2f\n", "conformal map (everything: assembly, 2 solves)", conformal);
  std::printf("%-46s %9.2f\n", "distortion measures", measuring);
  std::printf("\nratio conformal / reference: %.2f (target <= 2.5)\n", conformal / reference);
  std::printf("peak memory: %.2f GB (target <= 3 GB)\n", peakMemoryGB());
  std::printf("h = %.4f, flipped triangles %zu, xi_D %.4f, xi_C %.4f, xi_A %.2f\n", map.length,
              distortion.flippedFaces.size(), distortion.totalDirichlet, distortion.totalAngle,
              distortion.totalArea);
  std::printf(
      "for scale: the thesis reports 100 s for a 1.3 M-triangle colon with Haker's method\n");
  const bool met =
      conformal / reference <= 2.5 && peakMemoryGB() <= 3.0 && distortion.flippedFaces.empty();
  std::printf("%s\n", met ? "targets met" : "TARGETS MISSED");
  return met ? 0 : 1;
}
