// Benchmark: a 512 x 512 x 532 CT colonography phantom (0.78 x 0.78 x 0.8 mm, winding colon
// with folds and polyps, tagged fluid 8 mm deep in two stretches, gas pockets, noise) segmented
// into an opened colon surface with the default lumen settings (target <= 10 s with the fluid, <= 6 GB). The
// reference in the same run is a bare marching cubes of the whole volume at the same threshold,
// without any cleaning.
#include "BenchmarkSupport.h"
#include "IO/ImageConversion.h"
#include "Phantoms/CTPhantoms.h"
#include "Segmentation/SegmentationPipeline.h"

#include <vtkFlyingEdges3D.h>
#include <vtkImageData.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkPolyData.h>

#include <cstdio>
#include <cstdlib>

using namespace tubular;
using tubular::benchmark::peakMemoryGB;
using tubular::benchmark::Stopwatch;

int main(int argc, char** argv)
{
  phantoms::CTColonSpec spec;
  // Tagged fluid pooled in two long stretches of the colon, as after oral contrast.
  spec.fluidDepth = 8.0;
    // SegmentationBenchmark [n [slices]]: n x n x slices voxels (default 512 x 512 x 532; a
  // real CT colonography scan has 500 to 700 slices).
  if (argc > 1)
  {
    const int n = std::atoi(argv[1]);
    spec.size = {n, n, argc > 2 ? std::atoi(argv[2]) : n * 532 / 512};
  }
  Stopwatch phantomTime;
  const phantoms::CTColonPhantom phantom = phantoms::ctColonPhantom(spec);
  vtkNew<vtkMatrix4x4> ijkToRas;
  vtkSmartPointer<vtkImageData> image = toImageData(phantom.image, ijkToRas);
  std::printf(
      "CT phantom: %d x %d x %d voxels of %.2f x %.2f x %.2f mm, made in %.2f s (not counted)\n",
      spec.size[0], spec.size[1], spec.size[2], spec.spacing[0], spec.spacing[1], spec.spacing[2],
      phantomTime.seconds());

  const SegmentationSettings settings = colonLumenSettings();
  Stopwatch segmentTime;
  SegmentationResult result;
  try
  {
    result = segmentImage(image, ijkToRas, settings);
  }
  catch (const std::exception& error)
  {
    std::printf("segmentation failed: %s\n", error.what());
    return 1;
  }
  const double total = segmentTime.seconds();
  const double peak = peakMemoryGB();

  Stopwatch referenceTime;
  vtkNew<vtkFlyingEdges3D> bare;
  bare->SetInputData(image);
  bare->SetValue(0, settings.upper);
  bare->ComputeNormalsOff();
  bare->ComputeGradientsOff();
  bare->ComputeScalarsOff();
  bare->Update();
  const double reference = referenceTime.seconds();

  std::printf("\n%-28s %9s  %s\n", "step", "seconds", "");
  for (const auto& step : result.steps)
  {
    std::printf("%-28s %9.2f  %s\n", step.name.c_str(), step.seconds, step.detail.c_str());
  }
  std::printf("%-28s %9.2f\n", "CT to opened surface", total);
  std::printf("%-28s %9.2f  %lld triangles\n", "bare marching cubes (reference)", reference,
              static_cast<long long>(bare->GetOutput()->GetNumberOfPolys()));
  std::printf("\nsurface: %lld triangles, %d boundaries, genus %d, %d component(s)\n",
              static_cast<long long>(result.surface->GetNumberOfPolys()),
              static_cast<int>(result.topology.boundaryLoopSizes.size()), result.topology.genus,
              result.topology.componentCount);
  std::printf("ratio pipeline / bare marching cubes: %.2f\n", total / reference);
  std::printf("peak memory: %.2f GB\n", peak);
  const bool met = total <= 10.0 && peak <= 6.0 && tubeProblems(result.topology).empty();
  std::printf("%s (targets: <= 10 s, <= 6 GB, a valid tube)\n",
              met ? "targets met" : "TARGETS MISSED");
  return met ? 0 : 1;
}
