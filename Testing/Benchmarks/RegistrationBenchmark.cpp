// Benchmark: prone-supine registration of a pair of 250,000-vertex phantom colons (the whole
// case: the prone on another centreline, stretched, twisted, distended, rolled, turned over,
// from its other end). Prints the registration's stages and time (target <= 10 s), the whole
// command as a user runs it, surfaces to found points (tubular register, parameterizing both
// included; target <= 60 s) with its stages, the polyps' errors against the known answer, and a
// ratio against a reference in the same run: the stretch parameterization of the supine alone.
#include "BenchmarkSupport.h"
#include "IO/MarkupsIO.h"
#include "IO/MeshConversion.h"
#include "IO/MeshIO.h"
#include "IO/PhantomFiles.h"
#include "Parameterization/TubeParameterization.h"
#include "Registration/ColonRegistration.h"
#include "RunProcess.h"
#include "Scene/vtkTubularMarkupsNode.h"

#include <vtkPolyData.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <unistd.h>
#include <vector>

using namespace tubular;
using tubular::benchmark::peakMemoryGB;
using tubular::benchmark::Stopwatch;

namespace
{

std::vector<double> pointErrors(const std::string& found, const std::string& truth)
{
  vtkSmartPointer<vtkTubularMarkupsNode> a = readMarkups(found), b = readMarkups(truth);
  std::vector<double> errors;
  for (int k = 0; k < std::min(a->GetNumberOfControlPoints(), b->GetNumberOfControlPoints()); ++k)
  {
    double p[3], q[3];
    a->GetNthControlPointPosition(k, p);
    b->GetNthControlPointPosition(k, q);
    errors.push_back(std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                               (p[2] - q[2]) * (p[2] - q[2])));
  }
  std::sort(errors.begin(), errors.end());
  return errors;
}

} // namespace

int main()
{
  const std::string folder = "/tmp/tubular-registration-benchmark-" + std::to_string(::getpid());
  Stopwatch making;
  writeSupineProneScans(folder, 250000, 250000);
  std::printf("phantom pair of 250,000 vertices each written in %.1f s\n", making.seconds());
  const TriangleMesh supine = toTriangleMesh(readSurface(folder + "/supine.vtk"));
  const TriangleMesh prone = toTriangleMesh(readSurface(folder + "/prone.vtk"));

  // The algorithm alone, on both maps made here (the reference: the supine's parameterization).
  Stopwatch referenceTime;
  const TubeParameterization a = parameterizeTube(supine);
  const double reference = referenceTime.seconds();
  const TubeParameterization b = parameterizeTube(prone);
  Stopwatch time;
  const ColonRegistration registration = registerColons(a.tube.mesh, a.map, b.tube.mesh, b.map);
  const double seconds = time.seconds();
  const ColonRegistrationStatistics& s = registration.statistics();
  std::printf("\nregistration of %d against %d vertices: %.2f s\n", a.tube.mesh.vertexCount(),
              b.tube.mesh.vertexCount(), seconds);
  std::printf("  %-36s %6.2f s\n", "wall images", s.features);
  std::printf("  %-36s %6.2f s\n", "along and around (joint warp)", s.axial);
  std::printf("  %-36s %6.2f s\n", "made exact (warp, turns)", s.angular);
  std::printf("  %-36s %6.2f s (%d evaluations)\n", "B-spline refinement", s.refinement,
              s.refinementEvaluations);
  std::printf("  correlation %.3f, contrast %.3f, residual %.2f mm, smallest Jacobian %.3f%s\n",
              registration.correlation(), registration.contrast(), registration.meanResidual(),
              registration.minimumJacobian(), registration.poorMatch() ? ", POOR MATCH" : "");
  std::printf("reference (stretch parameterization of the supine): %.2f s; ratio %.2f\n", reference,
              seconds / std::max(1e-9, reference));
  std::printf("peak memory: %.2f GB\n", peakMemoryGB());

  // The whole command as a user runs it, file to file.
  const std::string found = folder + "/found.mrk.json";
  Stopwatch wall;
  const test::ProcessResult run =
      test::runProcess(TUBULAR_COMMAND, {"register", folder + "/supine.vtk", folder + "/prone.vtk",
                                         folder + "/supine-polyps.mrk.json", found,
                                         "--registrationImage", folder + "/registration.png",
                                         "--sourceFlatModel", folder + "/supine-flat.vtp"});
  const double command = wall.seconds();
  if (run.exitCode != 0)
  {
    std::printf("the command failed: %s\n", run.err.c_str());
    std::system(("rm -rf " + folder).c_str());
    return 1;
  }
  std::printf("\nwhole command (tubular register, surfaces to found points, image and flat "
              "model): %.2f s\n",
              command);
  for (const auto& [name, t] : tubular::benchmark::stageTimes(run.out))
  {
    std::printf("    %-48s %8.2f\n", name.c_str(), t);
  }
  const std::vector<double> errors = pointErrors(found, folder + "/prone-polyps.mrk.json");
  std::system(("rm -rf " + folder).c_str());
  if (errors.empty())
  {
    std::printf("no polyps to compare\n");
    return 1;
  }
  std::printf("polyps found again on the prone: %zu, median error %.2f mm, worst %.2f mm\n",
              errors.size(), errors[errors.size() / 2], errors.back());
  const bool met = seconds <= 10.0 && command <= 60.0;
  std::printf("%s (targets: registration <= 10 s, whole command <= 60 s)\n",
              met ? "targets met" : "TARGET MISSED");
  return met ? 0 : 1;
}
