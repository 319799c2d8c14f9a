// Benchmark: a parameterized colon phantom of 1.3 M triangles cut, flattened, shaded and
// rendered to a 4096 x 1024 PNG (target <= 10 s; the parameterization is timed apart). The
// reference in the same run is the conformal parameterization of the same mesh.
#include "BenchmarkSupport.h"
#include "IO/MeshConversion.h"
#include "Parameterization/TubeParameterization.h"
#include "Phantoms/TubePhantoms.h"
#include "Scene/ParameterizedModel.h"
#include "Scene/vtkTubularMarkupsNode.h"
#include "Scene/vtkTubularModelNode.h"
#include "Scene/vtkTubularParameterNode.h"
#include "vtkVirtualDissectionLogic.h"

#include <vtkNew.h>
#include <vtkPolyData.h>

#include <cstdio>
#include <cstdlib>
#include <string>

using namespace tubular;
using tubular::benchmark::peakMemoryGB;
using tubular::benchmark::Stopwatch;

int main(int argc, char** argv)
{
  phantoms::ColonSpec spec;
  spec.vertexCount = argc > 1 ? std::atoi(argv[1]) : 650000;
  const std::string image = argc > 2 ? argv[2] : "dissection-benchmark.png";
  const TriangleMesh colon = phantoms::colonPhantom(spec).mesh;
  std::printf("colon phantom: %d vertices, %d triangles\n", colon.vertexCount(), colon.faceCount());

  TubeParameterizationOptions options;
  options.method = ParameterizationMethod::Stretch;
  Stopwatch parameterizationTime;
  const TubeParameterization stretch = parameterizeTube(colon, options);
  const double parameterization = parameterizationTime.seconds();
  options.method = ParameterizationMethod::Conformal;
  Stopwatch referenceTime;
  parameterizeTube(colon, options);
  const double reference = referenceTime.seconds();

  vtkNew<vtkTubularModelNode> input, flat;
  vtkNew<vtkTubularMarkupsNode> centreline;
  vtkNew<vtkTubularParameterNode> parameters;
  vtkNew<vtkVirtualDissectionLogic> logic;
  logic->SetDefaultParameters(parameters);
  parameters->SetParameter(vtkVirtualDissectionLogic::MethodParameter, "none");
  input->SetName("colon");
  input->SetAndObservePolyData(parameterizedPolyData(stretch, toPolyData(colon)));

  Stopwatch unfoldTime;
  if (!logic->Unfold(input, parameters, flat, centreline))
  {
    std::printf("%s\n", logic->GetErrorMessage());
    return 1;
  }
  const double unfold = unfoldTime.seconds();
  Stopwatch renderTime;
  if (!logic->RenderFlatView(flat, 4096, 1024, "", image.c_str()))
  {
    std::printf("%s\n", logic->GetErrorMessage());
    return 1;
  }
  const double render = renderTime.seconds();
  const double total = unfold + render;

  std::printf("\n%-46s %9s\n", "stage", "seconds");
  std::printf("%-46s %9.2f\n", "stretch parameterization (not counted)", parameterization);
  std::printf("%-46s %9.2f\n", "conformal parameterization (reference)", reference);
  std::printf("%-46s %9.2f\n", "cut, flatten, centreline, shading normals", unfold);
  std::printf("%-46s %9.2f\n", "render 4096 x 1024 PNG", render);
  std::printf("%-46s %9.2f\n", "dissection total", total);
  std::printf("\nratio dissection / conformal parameterization: %.2f\n", total / reference);
  std::printf("peak memory: %.2f GB\n", peakMemoryGB());
  const bool met = total <= 10.0;
  std::printf("%s (target: dissection <= 10 s)\n", met ? "targets met" : "TARGETS MISSED");
  return met ? 0 : 1;
}
