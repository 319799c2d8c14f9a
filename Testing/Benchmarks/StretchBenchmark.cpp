// Benchmark: the stretch method on the colon phantom with 1.3 M triangles (target <= 120 s,
// xi_A <= 1.15, xi_C <= 1.15, no flipped triangle, peak memory <= 4 GB) and on a punched
// bone-like phantom of 60,000 vertices (target <= 10 s). The conformal method on the same
// meshes, in the same run, is the reference.
#include "BenchmarkSupport.h"
#include "Mesh/TubePreparation.h"
#include "Parameterization/ConformalCylindrical.h"
#include "Parameterization/Distortion.h"
#include "Parameterization/StretchCylindrical.h"
#include "Phantoms/TubePhantoms.h"

#include <cstdio>
#include <cstdlib>

using namespace tubular;
using tubular::benchmark::peakMemoryGB;
using tubular::benchmark::Stopwatch;

namespace
{

struct Outcome
{
  double seconds = 0.0;
  double referenceSeconds = 0.0;
  DistortionReport distortion;
};

Outcome run(const char* name, const TriangleMesh& input, bool open)
{
  TubePreparationOptions preparation;
  preparation.openClosedSurface = open;
  Stopwatch preparationTime;
  const PreparedTube tube = prepareTube(input, preparation);
  std::printf("\n%s: %d vertices, %d triangles (prepared in %.2f s)\n", name,
              tube.mesh.vertexCount(), tube.mesh.faceCount(), preparationTime.seconds());

  Stopwatch referenceTime;
  const CylindricalMap conformal = conformalCylindricalMap(tube.mesh, tube.ends);
  Outcome outcome;
  outcome.referenceSeconds = referenceTime.seconds();

  StretchStatistics statistics;
  Stopwatch stretchTime;
  const CylindricalMap stretch = stretchCylindricalMap(tube.mesh, tube.ends, {}, &statistics);
  outcome.seconds = stretchTime.seconds();
  outcome.distortion = measureDistortion(tube.mesh, stretch);
  const DistortionReport reference = measureDistortion(tube.mesh, conformal);

  std::printf("  %-40s %9.2f s\n", "hierarchy (progressive mesh)", statistics.hierarchySeconds);
  std::printf("  %-40s %9.2f s\n", "embedding (splits and sweeps)", statistics.embeddingSeconds);
  std::printf("  %-40s %9.2f s\n", "length optimization (Brent)", statistics.lengthSeconds);
  std::printf("  %-40s %9.2f s\n", "stretch method, total", outcome.seconds);
  std::printf("  %-40s %9.2f s\n", "reference: conformal method", outcome.referenceSeconds);
  std::printf("  ratio stretch / conformal: %.1f\n", outcome.seconds / outcome.referenceSeconds);
  std::printf("  sweeps %d, base mesh %d + %d vertices, unordered collapses %d, empty kernels %d\n",
              statistics.sweeps, statistics.baseVerticesFirstEnd, statistics.baseVerticesSecondEnd,
              statistics.unorderedCollapses, statistics.emptyKernels);
  std::printf("  %-10s %10s %10s %10s %10s %8s\n", "", "xi_S", "xi_A", "xi_C", "h", "flipped");
  std::printf("  %-10s %10.4f %10.4f %10.4f %10.4f %8zu\n", "stretch",
              outcome.distortion.totalStretch, outcome.distortion.totalArea,
              outcome.distortion.totalAngle, stretch.length,
              outcome.distortion.flippedFaces.size());
  std::printf("  %-10s %10.4f %10.4f %10.4f %10.4f %8zu\n", "conformal", reference.totalStretch,
              reference.totalArea, reference.totalAngle, conformal.length,
              reference.flippedFaces.size());
  return outcome;
}

} // namespace

int main(int argc, char** argv)
{
  phantoms::ColonSpec spec;
  spec.vertexCount = argc > 1 ? std::atoi(argv[1]) : 650000;
  const Outcome colon = run("colon phantom", phantoms::colonPhantom(spec).mesh, false);
  const Outcome bone =
      run("punched bone-like phantom", phantoms::boneLikeSurface(150.0, 62000), true);
  const double memory = peakMemoryGB();
  std::printf("\npeak memory: %.2f GB (target <= 4 GB)\n", memory);
  std::printf("for scale: the thesis reports 924 s for its 1.3 M-triangle colon\n");
  const bool met = colon.seconds <= 120.0 && colon.distortion.totalArea <= 1.15 &&
                   colon.distortion.totalAngle <= 1.15 && colon.distortion.flippedFaces.empty() &&
                   bone.seconds <= 10.0 && bone.distortion.flippedFaces.empty() && memory <= 4.0;
  std::printf("%s\n", met ? "targets met" : "TARGETS MISSED");
  return met ? 0 : 1;
}
