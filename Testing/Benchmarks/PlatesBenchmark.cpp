// Benchmark: PlateDesign on 88 subjects with a region of contact of about 4000 landmarks, plate
// counts 1 to 20 with 10 restarts each, as the thesis ran it. The algorithm alone (alignment,
// k-means over the plate counts, fitting errors) and the whole command file to file (a model
// folder written here, then `tubular plates`, pictures off), against a reference measured in the
// same run: one pass of Lloyd's assignment step over every subject and every centre for 20
// plates, the floor of one k-means iteration. Target: the whole command <= 30 s.
//
// Usage: PlatesBenchmark [subjects = 88] [region landmarks = 4000]
#include "BenchmarkSupport.h"
#include "Core/Random.h"
#include "IO/MeshConversion.h"
#include "IO/MeshIO.h"
#include "IO/OutputFolder.h"
#include "Plates/PlateClustering.h"
#include "RunProcess.h"
#include "Scene/ArrayNames.h"

#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

using namespace tubular;
using tubular::benchmark::peakMemoryGB;
using tubular::benchmark::stageTimes;
using tubular::benchmark::Stopwatch;

namespace
{

struct Grid
{
  int around = 0, along = 0;
  int index(int i, int j) const { return j * around + ((i % around) + around) % around; }
};

// A population of bent elliptic tubes of varying size, bend and section on one landmark grid.
std::vector<Eigen::Matrix<double, Eigen::Dynamic, 3>> population(const Grid& g, int count)
{
  Random random(3);
  std::vector<Eigen::Matrix<double, Eigen::Dynamic, 3>> subjects;
  for (int s = 0; s < count; ++s)
  {
    const double scale = random.uniform(0.85, 1.15), bend = random.uniform(0.0005, 0.0015);
    const double a = random.uniform(6.0, 8.0), b = random.uniform(4.0, 5.0);
    Eigen::Matrix<double, Eigen::Dynamic, 3> p(g.around * g.along, 3);
    for (int j = 0; j < g.along; ++j)
    {
      for (int i = 0; i < g.around; ++i)
      {
        const double theta = 2.0 * M_PI * i / g.around, z = 140.0 * j / (g.along - 1);
        p.row(g.index(i, j)) << scale * (a * std::cos(theta) + bend * (z - 70) * (z - 70)),
            scale * b * std::sin(theta), scale * z;
      }
    }
    subjects.push_back(p);
  }
  return subjects;
}

vtkSmartPointer<vtkPolyData> gridPoly(const Grid& g,
                                      const Eigen::Matrix<double, Eigen::Dynamic, 3>& p, double h)
{
  TriangleMesh mesh;
  mesh.V = p;
  mesh.F.resize(2 * g.around * (g.along - 1), 3);
  int f = 0;
  for (int j = 0; j + 1 < g.along; ++j)
  {
    for (int i = 0; i < g.around; ++i)
    {
      mesh.F.row(f++) << g.index(i, j), g.index(i + 1, j), g.index(i + 1, j + 1);
      mesh.F.row(f++) << g.index(i, j), g.index(i + 1, j + 1), g.index(i, j + 1);
    }
  }
  vtkSmartPointer<vtkPolyData> poly = toPolyData(mesh);
  vtkNew<vtkDoubleArray> uv;
  uv->SetName(arrays::CylindricalCoordinates);
  uv->SetNumberOfComponents(2);
  uv->SetNumberOfTuples(g.around * g.along);
  for (int j = 0; j < g.along; ++j)
  {
    for (int i = 0; i < g.around; ++i)
    {
      uv->SetTuple2(g.index(i, j), 2.0 * M_PI * i / g.around, h * j / (g.along - 1));
    }
  }
  poly->GetPointData()->AddArray(uv);
  vtkNew<vtkDoubleArray> length;
  length->SetName(arrays::CylinderLength);
  length->InsertNextValue(h);
  poly->GetFieldData()->AddArray(length);
  return poly;
}

void writeModelFolder(const std::string& folder, const Grid& g,
                      const std::vector<Eigen::Matrix<double, Eigen::Dynamic, 3>>& subjects)
{
  namespace fs = std::filesystem;
  const double h = 23.8;
  fs::create_directories(fs::path(folder) / "corresponded");
  vtkNew<vtkStringArray> ids;
  ids->SetName(arrays::SubjectIds);
  Eigen::Matrix<double, Eigen::Dynamic, 3> mean =
      Eigen::Matrix<double, Eigen::Dynamic, 3>::Zero(subjects[0].rows(), 3);
  for (size_t s = 0; s < subjects.size(); ++s)
  {
    const std::string id = "subject-" + std::to_string(s);
    ids->InsertNextValue(id);
    vtkSmartPointer<vtkPolyData> poly = gridPoly(g, subjects[s], h);
    vtkNew<vtkDoubleArray> identity;
    identity->SetName(arrays::SubjectToModel);
    identity->SetNumberOfComponents(16);
    identity->SetNumberOfTuples(1);
    for (int k = 0; k < 16; ++k)
    {
      identity->SetComponent(0, k, k % 5 == 0 ? 1.0 : 0.0);
    }
    poly->GetFieldData()->AddArray(identity);
    writeSurface(poly, folder + "/corresponded/" + id + ".vtp");
    mean += subjects[s] / static_cast<double>(subjects.size());
  }
  vtkSmartPointer<vtkPolyData> model = gridPoly(g, mean, h);
  model->GetFieldData()->AddArray(ids);
  vtkNew<vtkDoubleArray> coefficients, variances;
  coefficients->SetName(arrays::SubjectCoefficients);
  coefficients->SetNumberOfComponents(5);
  coefficients->SetNumberOfTuples(static_cast<vtkIdType>(subjects.size()));
  coefficients->Fill(0.0);
  variances->SetName(arrays::Variances);
  for (int m = 0; m < 5; ++m)
  {
    variances->InsertNextValue(1.0 / (m + 1));
  }
  model->GetFieldData()->AddArray(coefficients);
  model->GetFieldData()->AddArray(variances);
  // Mode m: every landmark moved along axis m % 3 by the same amount, so that the mode's
  // squared length is its variance (as the reader checks).
  for (int m = 0; m < 5; ++m)
  {
    vtkNew<vtkDoubleArray> mode;
    mode->SetName(("Mode" + std::to_string(m + 1)).c_str());
    mode->SetNumberOfComponents(3);
    mode->SetNumberOfTuples(model->GetNumberOfPoints());
    mode->Fill(0.0);
    const double size = std::sqrt(variances->GetValue(m) / model->GetNumberOfPoints());
    for (vtkIdType k = 0; k < model->GetNumberOfPoints(); ++k)
    {
      mode->SetComponent(k, m % 3, size);
    }
    model->GetPointData()->AddArray(mode);
  }
  writeSurface(model, folder + "/model.vtp");
  writeFolderManifest(folder, ".tubularssm", describeFolder(folder, ".tubularssm", "TubularSSM"));
}

} // namespace

int main(int argc, char** argv)
{
  const int count = argc > 1 ? std::atoi(argv[1]) : 88;
  const int regionLandmarks = argc > 2 ? std::atoi(argv[2]) : 4000;
  // The grid: 64 around; the region is half the circumference over the rows it needs.
  Grid g;
  g.around = 64;
  const int regionAround = g.around / 2;
  const int regionAlong = (regionLandmarks + regionAround - 1) / regionAround;
  g.along = regionAlong + 20;
  const auto subjects = population(g, count);
  std::vector<int> region;
  for (int j = 10; j < 10 + regionAlong; ++j)
  {
    for (int i = 0; i < regionAround; ++i)
    {
      region.push_back(g.index(i, j));
    }
  }
  std::printf("%d subjects, %d landmarks each, a region of contact of %zu landmarks\n", count,
              g.around * g.along, region.size());

  // The algorithm alone.
  Stopwatch total;
  std::vector<plates::Patch> rocs(count);
  for (int s = 0; s < count; ++s)
  {
    rocs[s] = subjects[s](region, Eigen::all);
  }
  Stopwatch aligning;
  const std::vector<plates::Patch> aligned = plates::alignPatches(rocs, rocs[0]);
  const double alignSeconds = aligning.seconds();
  plates::ClusteringSettings settings;
  settings.maxPlates = 20;
  settings.restarts = 10;
  Stopwatch clustering;
  const std::vector<plates::Clustering> result = plates::clusterPatches(aligned, settings);
  const double clusterSeconds = clustering.seconds();
  const double algorithm = total.seconds();
  // The reference: one assignment pass for 20 centres.
  Stopwatch reference;
  double check = 0.0;
  for (const plates::Patch& p : aligned)
  {
    for (const plates::Patch& c : result.back().centres)
    {
      check += (p - c).squaredNorm();
    }
  }
  const double pass = reference.seconds();
  std::printf("alignment %.3f s, k-means for 1..20 plates with 10 restarts and the errors %.3f s "
              "(algorithm %.3f s)\n",
              alignSeconds, clusterSeconds, algorithm);
  std::printf("reference: one assignment pass for 20 plates %.4f s (check %.3g); clustering / "
              "pass = %.0f\n",
              pass, check, clusterSeconds / pass);
  std::printf("E90 with 1, 4, 20 plates: %.3f, %.3f, %.3f mm\n", result[0].e90, result[3].e90,
              result[19].e90);

  // The whole command, file to file.
  const std::string folder = "/tmp/tubular-plates-benchmark-" + std::to_string(::getpid());
  std::system(("rm -rf '" + folder + "' && mkdir -p '" + folder + "'").c_str());
  Stopwatch writing;
  writeModelFolder(folder + "/model", g, subjects);
  std::printf("\nmodel folder written in %.1f s\n", writing.seconds());
  std::ostringstream box;
  box.precision(17);
  const double da = 2.0 * M_PI / g.around, dt = 1.0 / (g.along - 1);
  box << -0.5 * da << "," << (regionAround - 0.5) * da << "," << (10 - 0.5) * dt << ","
      << (10 + regionAlong - 0.5) * dt;
  Stopwatch wall;
  const test::ProcessResult run = test::runProcess(
      TUBULAR_COMMAND, {"plates", folder + "/model", folder + "/plates", "--regionBox", box.str(),
                        "--maxPlates", "20", "--restarts", "10", "--noPictures"});
  const double seconds = wall.seconds();
  if (run.exitCode != 0)
  {
    std::printf("the command failed: %s\n", run.err.c_str());
    return 1;
  }
  std::printf("tubular plates: %.2f s wall\n", seconds);
  for (const auto& [name, stageSeconds] : stageTimes(run.out))
  {
    std::printf("    %-52s %8.2f\n", name.c_str(), stageSeconds);
  }
  std::printf("ratio command / algorithm: %.2f\n", seconds / algorithm);
  std::printf("peak memory of this process: %.2f GB\n", peakMemoryGB());
  std::system(("rm -rf '" + folder + "'").c_str());
  const bool met = seconds <= 30.0;
  std::printf("%s (target: the whole command <= 30 s)\n", met ? "targets met" : "TARGETS MISSED");
  return met ? 0 : 1;
}
