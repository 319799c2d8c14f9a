// Benchmark: `tubular param` as a user runs it, file to file, on the colon phantom at 650,000
// vertices (1.3 M triangles), against a floor measured in the same run: reading the same file
// and one CHOLMOD factorization and solve of its cotangent Laplacian. Prints the command's own
// per-stage times. Targets: conformal <= 2.0 x the floor, tube checking and preparation <= 1 s,
// writing <= 1 s; stretch <= 45 s whole.
#include "BenchmarkSupport.h"
#include "IO/MeshConversion.h"
#include "IO/MeshIO.h"
#include "Mesh/MeshConnectivity.h"
#include "Mesh/TubePreparation.h"
#include "Parameterization/ConstrainedLaplacianSolver.h"
#include "Parameterization/CotangentLaplacian.h"
#include "Phantoms/TubePhantoms.h"
#include "RunProcess.h"

#include <vtkPolyData.h>

#include <cstdio>
#include <cstdlib>
#include <map>
#include <regex>
#include <string>
#include <unistd.h>

using namespace tubular;
using tubular::benchmark::stageTimes;
using tubular::benchmark::Stopwatch;
using tubular::benchmark::sumMatching;

namespace
{

struct CommandRun
{
  double wall = 0.0;
  std::map<std::string, double> stages;
  bool ok = false;
};

CommandRun runParam(const std::string& input, const std::string& output, const std::string& method)
{
  Stopwatch wall;
  const test::ProcessResult result =
      test::runProcess(TUBULAR_COMMAND, {"param", input, output, "--method", method});
  CommandRun run;
  run.wall = wall.seconds();
  run.ok = result.exitCode == 0;
  run.stages = stageTimes(result.out);
  if (!run.ok)
  {
    std::printf("the command failed: %s\n", result.err.c_str());
  }
  return run;
}

void printStages(const CommandRun& run)
{
  for (const auto& [name, seconds] : run.stages)
  {
    std::printf("    %-52s %8.2f\n", name.c_str(), seconds);
  }
}

} // namespace

int main(int argc, char** argv)
{
  phantoms::ColonSpec spec;
  spec.vertexCount = argc > 1 ? std::atoi(argv[1]) : 650000;
  const bool withStretch = !(argc > 2 && std::string(argv[2]) == "--conformal-only");
  const std::string folder = "/tmp/tubular-command-benchmark-" + std::to_string(::getpid());
  std::system(("mkdir -p " + folder).c_str());
  const std::string input = folder + "/colon.vtp", output = folder + "/colon-map.vtp";
  {
    const phantoms::ColonPhantom colon = phantoms::colonPhantom(spec);
    writeSurface(toPolyData(colon.mesh), input);
    std::printf("input: the colon phantom, %d vertices, %d triangles, written to %s\n",
                colon.mesh.vertexCount(), colon.mesh.faceCount(), input.c_str());
  }

  // The floor: read the file, then one factorization and solve of the Dirichlet Laplacian.
  Stopwatch floorTime;
  double floorRead = 0.0, floorSolve = 0.0;
  {
    Stopwatch reading;
    const TriangleMesh mesh = toTriangleMesh(readSurface(input));
    floorRead = reading.seconds();
    const PreparedTube tube = prepareTube(mesh);
    Stopwatch solving;
    const MeshConnectivity c = buildConnectivity(tube.mesh);
    const Eigen::SparseMatrix<double> L =
        cotangentStiffness(tube.mesh, c, halfCotangents(tube.mesh));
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
    ConstrainedLaplacianSolver solver(L);
    solver.factorize(fixed);
    const Eigen::VectorXd phi =
        solver.solve(Eigen::VectorXd::Zero(tube.mesh.vertexCount()), values);
    floorSolve = solving.seconds();
    std::printf("floor check: phi in [%.3f, %.3f]\n", phi.minCoeff(), phi.maxCoeff());
  }
  // The tube's preparation is not part of the floor: reading, assembly, factorization, solve.
  const double floor = floorRead + floorSolve;
  std::printf("floor: reading %.2f s + assembly, factorization and solve %.2f s = %.2f s "
              "(%.2f s with the preparation)\n",
              floorRead, floorSolve, floor, floorTime.seconds());

  const CommandRun conformal = runParam(input, output, "conformal");
  std::printf("\ntubular param --method conformal: %.2f s wall\n", conformal.wall);
  printStages(conformal);
  const double checking =
      conformal.stages.count("checking the tube") ? conformal.stages.at("checking the tube") : -1.0;
  const double writing = sumMatching(conformal.stages, "writing");
  const double ratio = conformal.wall / floor;
  std::printf("ratio to the floor: %.2f (target <= 2.0)\n", ratio);
  std::printf("checking the tube: %.2f s (target <= 1 s), writing: %.2f s (target <= 1 s)\n",
              checking, writing);
  bool met = conformal.ok && ratio <= 2.0 && checking <= 1.0 && writing <= 1.0;

  if (withStretch)
  {
    const CommandRun stretch = runParam(input, output, "stretch");
    std::printf("\ntubular param --method stretch: %.2f s wall (target <= 45 s)\n", stretch.wall);
    printStages(stretch);
    met = met && stretch.ok && stretch.wall <= 45.0;
  }
  std::system(("rm -rf " + folder).c_str());
  std::printf("%s\n", met ? "targets met" : "TARGETS MISSED");
  return met ? 0 : 1;
}
