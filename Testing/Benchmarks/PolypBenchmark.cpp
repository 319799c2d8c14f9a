// Benchmark: polyp candidates on phantom colons (folds between three teniae, sessile polyps of 4
// to 12 mm, some next to a fold). Prints the sensitivity for polyps of 6 mm and more and the
// false candidates per colon over ten colons, and the time on a colon of 250,000 vertices
// (target <= 5 s), with its stages; the reference in the same run is the per-vertex normals and
// one-ring mean of the same mesh (a pass over its neighbourhoods at the smallest scale).
#include "BenchmarkSupport.h"
#include "Detection/PolypDetection.h"
#include "IO/MeshConversion.h"
#include "IO/MeshIO.h"
#include "Phantoms/PolypPhantoms.h"
#include "PolypMatching.h"
#include "RunProcess.h"
#include "Unfolding/ShadingNormals.h"

#include <algorithm>
#include <vtkPolyData.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <unistd.h>

using namespace tubular;
using tubular::benchmark::peakMemoryGB;
using tubular::benchmark::Stopwatch;

int main()
{
  int reportable = 0, found = 0, falseCandidates = 0, colons = 0, polyps = 0;
  double worstSize = 0.0;
    std::vector<double> sizeErrors; // measured - true, mm
  int levelFound[4] = {0, 0, 0, 0}, levelFalse[4] = {0, 0, 0, 0};
  std::printf("%-6s %8s %10s %8s %8s %8s\n", "colon", "polyps", ">= 6 mm", "found", "false",
              "seconds");
  for (std::uint64_t seed = 1; seed <= 10; ++seed)
  {
    phantoms::DetectionColonSpec spec;
    spec.vertexCount = 120000;
    spec.polyps = 9;
    spec.seed = seed;
    const phantoms::DetectionColonPhantom phantom = phantoms::detectionColonPhantom(spec);
    Stopwatch time;
        const PolypDetection detection = detectPolyps(phantom.mesh);
    // The other sensitivity levels on the same colon: the trade-off.
    for (int level : {1, 3})
    {
      PolypDetectionOptions options;
      options.sensitivity = level;
      const tubular::testing::PolypMatch other =
          tubular::testing::matchPolyps(phantom, detectPolyps(phantom.mesh, options));
      levelFound[level] += other.found;
      levelFalse[level] += other.falseCandidates;
    }
    const double seconds = time.seconds();
    const tubular::testing::PolypMatch m = tubular::testing::matchPolyps(phantom, detection);
    const int colonReportable = m.reportable, colonFound = m.found, colonFalse = m.falseCandidates;
    worstSize = std::max(worstSize, m.worstSizeError);
    for (size_t p = 0; p < phantom.polyps.size(); ++p)
    {
      if (m.candidateOf[p] >= 0 && phantom.polyps[p].size >= 6.0)
      {
        sizeErrors.push_back(detection.candidates[m.candidateOf[p]].size - phantom.polyps[p].size);
      }
    }
    // Why each missed polyp was missed: the dropped region nearest its top, if any.
    for (size_t p = 0; p < phantom.polyps.size(); ++p)
    {
      const phantoms::SessilePolyp& polyp = phantom.polyps[p];
      if (polyp.size < 6.0 || m.candidateOf[p] >= 0)
      {
        continue;
      }
      std::string why = "no cap-like region";
      double nearest = std::max(5.0, 0.5 * polyp.size + 2.0);
      for (const auto& [apex, reason] : detection.dropped)
      {
        if ((apex - polyp.top).norm() < nearest)
        {
          nearest = (apex - polyp.top).norm();
          why = reason;
        }
      }
            int top = 0;
      for (int v = 0; v < phantom.mesh.vertexCount(); ++v)
      {
        if ((phantom.mesh.V.row(v).transpose() - polyp.top).norm() <
            (phantom.mesh.V.row(top).transpose() - polyp.top).norm())
        {
          top = v;
        }
      }
      std::printf("         missed: %.1f mm polyp (height %.1f)%s: %s (at its top: shape index "
                  "%.2f, curvedness %.3f /mm)\n",
                  polyp.size, polyp.height, polyp.nextToFold ? " next to a fold" : "",
                  why.c_str(), detection.curvature.shapeIndex[top],
                  detection.curvature.curvedness[top]);
    }
    std::printf("%-6d %8zu %10d %8d %8d %8.2f\n", static_cast<int>(seed), phantom.polyps.size(),
                colonReportable, colonFound, colonFalse, seconds);
    reportable += colonReportable;
    found += colonFound;
    falseCandidates += colonFalse;
    polyps += static_cast<int>(phantom.polyps.size());
    ++colons;
  }
  std::printf("\n%d colons, %d polyps (%d of 6 mm or more): sensitivity %.1f %% (%d found), "
              "%.2f false candidates per colon, sizes within %.1f mm\n",
              colons, polyps, reportable, 100.0 * found / std::max(1, reportable), found,
              static_cast<double>(falseCandidates) / colons, worstSize);
    for (int level : {1, 3})
  {
    std::printf("sensitivity %s: %.1f %% found, %.2f false candidates per colon\n",
                level == 1 ? "low " : "high", 100.0 * levelFound[level] / std::max(1, reportable),
                static_cast<double>(levelFalse[level]) / colons);
  }
  if (!sizeErrors.empty())
  {
    std::vector<double> absolute;
    for (double e : sizeErrors)
    {
      absolute.push_back(std::abs(e));
    }
    std::sort(absolute.begin(), absolute.end());
    std::sort(sizeErrors.begin(), sizeErrors.end());
    std::printf(
        "size error of the polyps found (measured - true): from %.1f to %.1f mm; |error| "
        "median %.2f, 90th percentile %.2f mm; within 1.5 mm: %.0f %%\n",
        sizeErrors.front(), sizeErrors.back(), absolute[absolute.size() / 2],
        absolute[std::min(absolute.size() - 1, absolute.size() * 9 / 10)],
        100.0 * std::count_if(absolute.begin(), absolute.end(), [](double e) { return e <= 1.5; }) /
            absolute.size());
  }

  phantoms::DetectionColonSpec spec;
  spec.vertexCount = 250000;
  spec.polyps = 9;
  spec.seed = 5;
  const phantoms::DetectionColonPhantom large = phantoms::detectionColonPhantom(spec);
  Stopwatch referenceTime;
  const Eigen::MatrixX3d normals = vertexNormals(large.mesh);
  const double reference = referenceTime.seconds();
  Stopwatch time;
  const PolypDetection detection = detectPolyps(large.mesh);
  const double seconds = time.seconds();
  std::printf("\ncolon of %d vertices, %d triangles: %zu candidates in %.2f s\n",
              large.mesh.vertexCount(), large.mesh.faceCount(), detection.candidates.size(),
              seconds);
  for (const auto& [stage, s] : detection.stageSeconds)
  {
    std::printf("  %-24s %6.2f s\n", stage.c_str(), s);
  }
  std::printf("reference (vertex normals of the same mesh): %.3f s; ratio %.1f\n", reference,
              seconds / std::max(1e-9, reference));
  std::printf("peak memory: %.2f GB\n", peakMemoryGB());
  // The whole command as a user runs it, file to file.
  const std::string folder = "/tmp/tubular-polyp-benchmark-" + std::to_string(::getpid());
  std::system(("mkdir -p " + folder).c_str());
  const std::string input = folder + "/colon.vtp", output = folder + "/candidates.mrk.json";
  writeSurface(toPolyData(large.mesh), input);
  Stopwatch wall;
  const test::ProcessResult run = test::runProcess(TUBULAR_COMMAND, {"polyps", input, output});
  const double command = wall.seconds();
  std::system(("rm -rf " + folder).c_str());
  if (run.exitCode != 0)
  {
    std::printf("the command failed: %s\n", run.err.c_str());
    return 1;
  }
  std::printf("whole command (tubular polyps, file to file): %.2f s\n", command);
  for (const auto& [name, s] : tubular::benchmark::stageTimes(run.out))
  {
    std::printf("    %-40s %8.2f\n", name.c_str(), s);
  }
  const bool met = seconds <= 5.0 && command <= 5.0;
  std::printf("%s (target: <= 5 s on 250,000 vertices)\n", met ? "target met" : "TARGET MISSED");
  return met ? 0 : 1;
}
