// Benchmark: a whole closed colon of 100k triangles with a handle (a fold touching the opposite
// wall), unfolded as a user runs it, file to file: `tubular unfold colon.vtp flat.vtp
// --openEnds --openingPoint ... --openingPoint ...` repairs it, opens it at its two ends,
// parameterizes and unfolds it. Prints the command's per-stage times, and the algorithm alone in
// this process: the repair, and the parameterization of the repaired surface against the same
// parameterization of the same colon without the handle (the reference). Target: whole command
// <= 15 s.
#include "BenchmarkSupport.h"
#include "IO/MeshConversion.h"
#include "IO/MeshIO.h"
#include "Mesh/MeshConnectivity.h"
#include "Mesh/MeshGeometry.h"
#include "Mesh/MeshTopology.h"
#include "Phantoms/DefectPhantoms.h"
#include "Phantoms/TubePhantoms.h"
#include "RunProcess.h"
#include "Segmentation/SurfaceRepair.h"

#include <vtkPolyData.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <unistd.h>

using namespace tubular;
using tubular::benchmark::stageTimes;
using tubular::benchmark::Stopwatch;

namespace
{

std::string lps(const Eigen::Vector3d& ras)
{
  return std::to_string(-ras.x()) + "," + std::to_string(-ras.y()) + "," + std::to_string(ras.z());
}

} // namespace

int main(int argc, char** argv)
{
  phantoms::ColonSpec spec;
  spec.vertexCount = argc > 1 ? std::atoi(argv[1]) : 50000;
  const std::string folder = "/tmp/tubular-repair-benchmark-" + std::to_string(::getpid());
  std::system(("mkdir -p " + folder).c_str());
  const std::string input = folder + "/closed-colon.vtp", flat = folder + "/flat.vtp";

  const TriangleMesh open = phantoms::colonPhantom(spec).mesh;
  const auto loops = boundaryLoops(open, buildConnectivity(open));
  const std::array<Eigen::Vector3d, 2> ends = {loopCentroid(open, loops[0]),
                                               loopCentroid(open, loops[1])};
  const TriangleMesh closed = phantoms::colonWithTouchingFolds(spec, true, 0.3);
  writeSurface(toPolyData(closed), input);
  const TopologyReport topology = analyzeTopology(closed);
  std::printf("input: closed colon phantom with a fold touching the opposite wall, %d vertices, "
              "%d triangles, genus %d, %zu boundary loops\n",
              closed.vertexCount(), closed.faceCount(), topology.genus,
              topology.boundaryLoopSizes.size());

  // The whole command, file to file.
  Stopwatch wall;
  const test::ProcessResult result =
      test::runProcess(TUBULAR_COMMAND, {"unfold", input, flat, "--openEnds", "--openingPoint",
                                         lps(ends[0]), "--openingPoint", lps(ends[1])});
  const double command = wall.seconds();
  if (result.exitCode != 0)
  {
    std::printf("the command failed: %s\n", result.err.c_str());
    return 1;
  }
  std::printf("\nwhole command (tubular unfold, file to file): %.2f s\n", command);
  for (const auto& [name, seconds] : stageTimes(result.out))
  {
    std::printf("    %-52s %8.2f\n", name.c_str(), seconds);
  }
  const auto warning = result.err.find("warning: input repaired");
  if (warning != std::string::npos)
  {
    std::printf("  %s", result.err.substr(warning, result.err.find('\n', warning) - warning + 1).c_str());
  }

  // The algorithm alone, in this process.
  TubeParameterizationOptions options;
  options.preparation.openClosedSurface = true;
  options.preparation.opening.centres = ends;
  Stopwatch repairClock;
  SurfaceRepairReport report;
  const TriangleMesh repaired = repairSurface(closed, {}, report);
  const double repair = repairClock.seconds();
  Stopwatch parameterizeClock;
  const TubeParameterization mapped = parameterizeTube(repaired, options);
  const double parameterize = parameterizeClock.seconds();
  const TriangleMesh plain = phantoms::withCappedEnds(open);
  Stopwatch referenceClock;
  const TubeParameterization reference = parameterizeTube(plain, options);
  const double referenceSeconds = referenceClock.seconds();

  std::printf("\n%-52s %9s\n", "algorithm alone", "seconds");
  std::printf("%-52s %9.2f\n", ("repair (" + report.method + ")").c_str(), repair);
  std::printf("%-52s %9.2f\n", "open and parameterize the repaired colon", parameterize);
  std::printf("%-52s %9.2f\n", "reference: the same colon without the handle", referenceSeconds);
  std::printf("\nratio (repair + parameterization) / reference: %.2f\n",
              (repair + parameterize) / referenceSeconds);
  std::printf("repaired surface from the input: mean %.4f mm, largest %.2f mm; flipped triangles "
              "%zu (reference %zu)\n",
              report.meanDistance, report.maxDistance, mapped.distortion.flippedFaces.size(),
              reference.distortion.flippedFaces.size());
  std::printf("peak memory: %.2f GB\n", benchmark::peakMemoryGB());
  const bool met = command <= 15.0 && mapped.distortion.flippedFaces.empty();
  std::printf("%s (target: whole command <= 15 s)\n", met ? "targets met" : "TARGETS MISSED");
  std::system(("rm -rf " + folder).c_str());
  return met ? 0 : 1;
}
