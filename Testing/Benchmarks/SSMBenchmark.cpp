// Benchmark: `tubular ssm build` as a user runs it, file to file, on 25 clavicle-like label maps
// at 0.45 mm voxels (about 60,000 surface vertices each), with the command's per-stage times and,
// from its summary.json, each correspondence stage's description length, iterations, min det J
// and the B-spline fit RMS. Then the algorithm alone: one evaluation of the level-3 objective
// (value and gradient, about 4000 landmarks) at 25, 50 and 100 subjects, against a floor measured
// in the same run: the eigenvalues of the same landmark matrix's Gram matrix, which every
// evaluation has to compute. The command's preparation is compared with one subject prepared in
// this process. Then `tubular ssm analyze` on the model. Targets: the whole command <= 15 min and
// <= 8 GB peak memory; the four quality measures <= 120 s.
//
// Usage: SSMBenchmark [subjects = 25] [voxel mm = 0.45]
//        SSMBenchmark tubes [subjects = 16] [vertices = 5808]   (see tubesBenchmark)
#include "BenchmarkSupport.h"
#include "Core/Random.h"
#include "FeatureTransfer.h"
#include "IO/MeshConversion.h"
#include "IO/MeshIO.h"
#include "IO/PhantomFiles.h"
#include "Parameterization/TubeParameterization.h"
#include "Phantoms/TubePhantoms.h"
#include "RunProcess.h"
#include "SSMPreparation.h"
#include "SSMSubjects.h"
#include "Scene/ArrayNames.h"
#include "Shape/Correspondence.h"
#include "Shape/ShapeModel.h"
#include "Spline/CylindricalSurface.h"
#include "Spline/Reparameterization.h"

#include <vtkDataArray.h>
#include <vtkPointData.h>

#include <nlohmann/json.hpp>

#include <Eigen/Eigenvalues>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <sys/resource.h>
#include <unistd.h>

using namespace tubular;
using tubular::benchmark::stageTimes;
using tubular::benchmark::Stopwatch;

namespace
{

double childPeakMemoryGB()
{
  rusage usage{};
  getrusage(RUSAGE_CHILDREN, &usage);
  return static_cast<double>(usage.ru_maxrss) / (1024.0 * 1024.0);
}

// A population of bent tubes with elliptic, bulging sections on the domain [0, 2 pi) x [0, h],
// fitted as the command fits its subjects (16 control points around, 10,000 samples).
std::vector<shape::CorrespondenceSubject> fittedTubes(int count, double h)
{
  Random random(11);
  std::vector<shape::CorrespondenceSubject> subjects(count);
  const Eigen::Matrix<double, Eigen::Dynamic, 2> samples =
      spline::uniformParameterSamples(10000, h);
  for (auto& s : subjects)
  {
    const double a = random.uniform(6.0, 8.0), b = random.uniform(4.0, 5.0);
    const double bend = random.uniform(0.002, 0.006), length = random.uniform(120.0, 160.0);
    const double bump = random.uniform(0.0, 1.0), where = random.uniform(0.3, 0.7);
    Eigen::Matrix<double, Eigen::Dynamic, 3> points(samples.rows(), 3);
    for (Eigen::Index k = 0; k < samples.rows(); ++k)
    {
      const double u0 = samples(k, 0), t = samples(k, 1) / h, z = length * t;
      const double r = 1.0 + 0.3 * bump * std::exp(-std::pow((t - where) / 0.15, 2));
      points.row(k) << r * a * std::cos(u0) + bend * z * z, r * b * std::sin(u0), z;
    }
    s.surface =
        spline::fitCylindricalSurface(samples, points, 16, spline::alongKnotCount(16, h), h);
  }
  shape::prepareSubjects(subjects);
  return subjects;
}

struct EvaluationTiming
{
  double evaluation = 0.0; // s, value and gradient
  double floor = 0.0;      // s, Gram eigenvalues of the same landmark matrix
  int landmarks = 0;
};

EvaluationTiming timeEvaluation(int count, double h)
{
  const std::vector<shape::CorrespondenceSubject> subjects = fittedTubes(count, h);
  shape::CorrespondenceSettings settings;
  const int level = 3;
  const spline::ReparameterizationGrid grid = spline::ReparameterizationGrid::forLevel(level, h);
  const shape::LandmarkGrid landmarks =
      shape::landmarkGrid(settings.landmarks << (2 * (level - 1)), h);
  Random random(5);
  std::vector<shape::SubjectPose> poses(count);
  for (auto& pose : poses)
  {
    // A small, valid deformation so that the fold check and the deformation terms do work.
    pose.deformation = Eigen::VectorXd::NullaryExpr(grid.parameterCount(),
                                                    [&] { return random.uniform(-0.01, 0.01); });
  }
  const Eigen::VectorXd global = Eigen::VectorXd::Zero(grid.parameterCount());
  shape::CorrespondenceObjective objective(
      subjects, landmarks, &grid, &grid, settings,
      shape::CorrespondenceObjective::Rotation | shape::CorrespondenceObjective::Translation |
          shape::CorrespondenceObjective::Angle | shape::CorrespondenceObjective::Deformation);
  objective.setState(poses, global);
  const Eigen::VectorXd x = objective.pack(poses, global);
  Eigen::VectorXd gradient;
  double value = objective(x, gradient); // warm the buffers
  const int repeats = count <= 25 ? 20 : 10;
  Stopwatch evaluation;
  for (int r = 0; r < repeats; ++r)
  {
    value = objective(x, gradient);
  }
  EvaluationTiming timing;
  timing.evaluation = evaluation.seconds() / repeats;
  timing.landmarks = landmarks.count();
  if (!std::isfinite(value))
  {
    std::printf("the objective is not finite at the benchmark state\n");
    std::exit(1);
  }
  // The floor: the landmark matrix's centred Gram matrix and its eigenvalues.
  const shape::LandmarkMatrix X = objective.landmarks(poses, global);
  Stopwatch floor;
  double check = 0.0;
  for (int r = 0; r < repeats; ++r)
  {
    const Eigen::MatrixXd centred = X.colwise() - X.rowwise().mean();
    const Eigen::MatrixXd gram = centred.transpose() * centred;
    check += Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(gram, Eigen::EigenvaluesOnly)
                 .eigenvalues()
                 .sum();
  }
  timing.floor = floor.seconds() / repeats;
  if (!(check > 0.0))
  {
    std::printf("the floor computation went wrong\n");
    std::exit(1);
  }
  return timing;
}

} // namespace

// The reference in this process: the first subject of `input` prepared (segmented, opened,
// parameterized), in seconds; -1 when it cannot be.
double referenceSeconds(const std::string& input)
{
  const ssm::SubjectList list = ssm::discoverSubjects(input);
  Stopwatch one;
  const ssm::PreparedSubject reference = ssm::prepareSubject(list.subjects.front(), {}, "");
  const double seconds = one.seconds();
  if (!reference.ok)
  {
    std::printf("the reference subject could not be prepared: %s\n", reference.problem.c_str());
    return -1.0;
  }
  std::printf("reference: %s prepared in this process in %.2f s (%d vertices)\n",
              reference.id.c_str(), seconds, reference.mesh.vertexCount());
  return seconds;
}

struct Build
{
  bool ok = false;
  double seconds = 0.0, memory = 0.0; // wall, peak GB
  nlohmann::json summary;
};

// `tubular ssm build` as a user runs it, with its stage times printed.
Build buildModel(const std::string& input, const std::string& output, int threads)
{
  Build build;
  Stopwatch wall;
  const test::ProcessResult run = test::runProcess(
      TUBULAR_COMMAND, {"ssm", "build", input, output, "--threads", std::to_string(threads)});
  build.seconds = wall.seconds();
  build.memory = childPeakMemoryGB();
  if (run.exitCode != 0)
  {
    std::printf("the command failed (exit %d): %s\n", run.exitCode, run.err.c_str());
    return build;
  }
  std::printf("\ntubular ssm build (%d threads): %.1f s wall, peak memory %.2f GB\n", threads,
              build.seconds, build.memory);
  for (const auto& [name, stageSeconds] : stageTimes(run.out))
  {
    std::printf("    %-52s %8.2f\n", name.c_str(), stageSeconds);
  }
  std::ifstream summaryFile(output + "/summary.json");
  build.summary = nlohmann::json::parse(summaryFile);
  build.ok = true;
  return build;
}

// The known-correspondence tubes (Phantoms/FeatureTubes.h) as a user builds their model, file to
// file: the command's stages, each stage's transfer error of the two features and the subjects
// whose ends came out the wrong way round, and the preparation against one subject prepared in
// this process. Target at 100 subjects of 30,000 vertices: the whole command <= 15 min.
int tubesBenchmark(int count, int vertices)
{
  const std::string folder = "/tmp/tubular-ssm-tubes-benchmark-" + std::to_string(::getpid());
  const std::string input = folder + "/tubes", output = folder + "/model";
  std::system(("rm -rf '" + folder + "' && mkdir -p '" + folder + "'").c_str());
  phantoms::FeatureTubeSpec spec;
  spec.count = count;
  spec.around = std::max(12, static_cast<int>(std::lround(std::sqrt(vertices / 2.5))));
  spec.along = std::max(8, vertices / spec.around);
  Stopwatch writing;
  const std::vector<phantoms::FeatureTube> tubes = writeFeatureTubePopulation(input, spec);
  std::printf("input: %d tubes of %d vertices in random poses (half of them the other end "
              "first), written in %.1f s to %s\n",
              count, spec.around * spec.along, writing.seconds(), input.c_str());
  const double perSubject = referenceSeconds(input);
  if (perSubject < 0.0)
  {
    return 1;
  }
  const int threads = 2;
  const Build build = buildModel(input, output, threads);
  if (!build.ok)
  {
    return 1;
  }
  const double seconds = build.seconds, memory = build.memory;
  const nlohmann::json& summary = build.summary;
  std::printf("    %-8s %9s %9s %10s %6s %8s %10s %9s %9s  %s\n", "stage", "landmarks", "mu before",
              "mu after", "iter", "seconds", "min det J", "bump mm", "swell mm", "stop");
  for (const auto& stage : summary["stages"])
  {
    const std::string name = stage["name"].get<std::string>();
    const bool kept = stage["kept"].get<bool>();
    const test::FeatureErrors e =
        kept ? test::featureErrors(output, name, tubes) : test::FeatureErrors{-1.0, -1.0};
    std::printf("    %-8s %9d %9.2f %10.2f %6d %8.1f %10.3f %9.2f %9.2f  %s\n", name.c_str(),
                stage["landmarks"].get<int>(), stage["descriptionLengthBefore"].get<double>(),
                stage["descriptionLength"].get<double>(), stage["iterations"].get<int>(),
                stage["seconds"].get<double>(), stage["minimumDeterminant"].get<double>(), e.bump,
                e.swelling, stage["stop"].get<std::string>().c_str());
  }
  int unclear = 0;
  for (const auto& [id, subject] : summary["subjects"].items())
  {
    unclear += subject["endOrder"]["clear"].get<bool>() ? 0 : 1;
  }
  // Reversed: the bump's landmark in the other half of the domain than most subjects'.
  const std::vector<std::string> ids = [&]
  {
    std::vector<std::string> v;
    for (int i = 0; i < count; ++i)
    {
      v.push_back(featureTubeId(i, count));
    }
    return v;
  }();
  const auto landmarks = test::stageLandmarks(output, "", ids);
  const double h = summary["meanLength"].get<double>();
  vtkSmartPointer<vtkPolyData> grid = readSurface(output + "/corresponded/" + ids[0] + ".vtp");
  vtkDataArray* uv = grid->GetPointData()->GetArray(arrays::CylindricalCoordinates);
  int bumpFirst = 0;
  for (int i = 0; i < count; ++i)
  {
    Eigen::Index k = 0;
    (landmarks[i].rowwise() - tubes[i].bumpTop.transpose()).rowwise().squaredNorm().minCoeff(&k);
    bumpFirst += uv->GetComponent(k, 1) < 0.5 * h ? 1 : 0;
  }
  const int reversed = std::min(bumpFirst, count - bumpFirst);
  const double preparation = summary["preparationSeconds"].get<double>();
  std::printf("subjects the wrong way round: %d of %d; end orders too close to call: %d\n",
              reversed, count, unclear);
  std::printf("preparation %.1f s: ratio to %d x the in-process reference / %d threads: %.2f\n",
              preparation, count, threads, preparation / (count * perSubject / threads));
  std::system(("rm -rf '" + folder + "'").c_str());
  const bool met = seconds <= 15 * 60.0 && reversed == 0;
  std::printf("whole command %.1f min (target <= 15 at 100 subjects), %.2f GB: %s\n",
              seconds / 60.0, memory, met ? "targets met" : "TARGETS MISSED");
  return met ? 0 : 1;
}

// The repair of a closed surface (voxelized at 0.5 mm and extracted again), then opened and
// parameterized as TubularSSM prepares a subject: with the extracted surface decimated back to
// the input's resolution (as shipped) against the surface as extracted (the reference, in this
// process). Input: a closed surface file, or a 450 mm bone-like surface of 19,000 vertices.
int repairBenchmark(const std::string& path)
{
  TriangleMesh input;
  if (path.empty())
  {
    input = phantoms::boneLikeSurface(450.0, 19000);
  }
  else
  {
    Stopwatch reading;
    input = toTriangleMesh(readSurface(path));
    std::printf("read %s in %.2f s\n", path.c_str(), reading.seconds());
  }
  std::printf("input: %d vertices, %d triangles\n", input.vertexCount(), input.faceCount());
  double total[2] = {0.0, 0.0};
  for (const bool decimate : {false, true})
  {
    nlohmann::json report;
    Stopwatch repairing;
    const TriangleMesh repaired = ssm::repairClosedSurface(input, 0.5, report, decimate);
    const double repairSeconds = repairing.seconds();
    TubeParameterizationOptions options;
    options.preparation.openClosedSurface = true;
    Stopwatch mapping;
    const TubeParameterization map = parameterizeTube(repaired, options);
    const double mapSeconds = mapping.seconds();
    total[decimate] = repairSeconds + mapSeconds;
    std::printf("%s: extracted %d vertices, kept %d; repair %.2f s, open + stretch map %.2f s "
                "(%zu flipped), mean distance to the input %.3f mm\n",
                decimate ? "decimated to the input's resolution" : "reference, as extracted",
                report["repair"]["verticesExtracted"].get<int>(),
                report["repair"]["vertices"].get<int>(), repairSeconds, mapSeconds,
                map.distortion.flippedFaces.size(), report["repair"]["meanDistance"].get<double>());
  }
  std::printf("repaired subject prepared in %.1f s against %.1f s as extracted: ratio %.3f\n",
              total[1], total[0], total[1] / total[0]);
  return 0;
}

int main(int argc, char** argv)
{
  if (argc > 1 && std::string(argv[1]) == "repair")
  {
    return repairBenchmark(argc > 2 ? argv[2] : "");
  }
  if (argc > 1 && std::string(argv[1]) == "tubes")
  {
    return tubesBenchmark(argc > 2 ? std::atoi(argv[2]) : 16, argc > 3 ? std::atoi(argv[3]) : 5808);
  }
  const int count = argc > 1 ? std::atoi(argv[1]) : 25;
  const double voxel = argc > 2 ? std::atof(argv[2]) : 0.45;
  const std::string folder = "/tmp/tubular-ssm-benchmark-" + std::to_string(::getpid());
  const std::string input = folder + "/clavicles", output = folder + "/model";
  std::system(("rm -rf '" + folder + "' && mkdir -p '" + folder + "'").c_str());
  Stopwatch writing;
  writeClaviclePopulation(input, count, voxel);
  std::printf("input: %d clavicle-like label maps at %.2f mm voxels, written in %.1f s to %s\n",
              count, voxel, writing.seconds(), input.c_str());

  // Reference in this process: one subject prepared (segmented, opened, parameterized).
  const double perSubject = referenceSeconds(input);
  if (perSubject < 0.0)
  {
    return 1;
  }

  // The command as a user runs it.
  const int threads = 2;
  const Build build = buildModel(input, output, threads);
  if (!build.ok)
  {
    return 1;
  }
  const double seconds = build.seconds, memory = build.memory;
  const nlohmann::json& summary = build.summary;
  double vertices = 0.0, worstFit = 0.0, meanFit = 0.0;
  for (const auto& [id, subject] : summary["subjects"].items())
  {
    vertices += subject.value("vertices", 0);
    worstFit = std::max(worstFit, subject.value("fitRms", 0.0));
    meanFit += subject.value("fitRms", 0.0);
  }
  const double modelled = summary["subjectsModelled"].get<double>();
  std::printf("subjects modelled %.0f, %.0f surface vertices on average, B-spline fit RMS mean "
              "%.3f mm, largest %.3f mm\n",
              modelled, vertices / modelled, meanFit / modelled, worstFit);
  std::printf("    %-8s %9s %9s %10s %6s %8s %10s %10s  %s\n", "stage", "landmarks", "mu before",
              "mu after", "iter", "seconds", "s / eval", "min det J", "stop");
  for (const auto& stage : summary["stages"])
  {
    std::printf("    %-8s %9d %9.2f %10.2f %6d %8.1f %10.4f %10.3f  %s\n",
                stage["name"].get<std::string>().c_str(), stage["landmarks"].get<int>(),
                stage["descriptionLengthBefore"].get<double>(),
                stage["descriptionLength"].get<double>(), stage["iterations"].get<int>(),
                stage["seconds"].get<double>(), stage["secondsPerEvaluation"].get<double>(),
                stage["minimumDeterminant"].get<double>(),
                stage["stop"].get<std::string>().c_str());
  }
  const double preparation = summary["preparationSeconds"].get<double>();
  std::printf("preparation %.1f s for %d subjects: ratio to %d x the in-process reference / %d "
              "threads: %.2f\n",
              preparation, count, count, threads, preparation / (count * perSubject / threads));
  std::printf("for scale: the thesis reports 157 min for the correspondence of 25 clavicles and "
              "40 min to parameterize 88\n");

  // The algorithm alone.
  const double h = summary["meanLength"].get<double>();
  std::printf("\none objective evaluation, level 3 (value and gradient), h = %.2f:\n", h);
  std::printf("    %8s %9s %12s %12s %8s\n", "subjects", "landmarks", "evaluation", "floor",
              "ratio");
  for (int subjects : {25, 50, 100})
  {
    const EvaluationTiming t = timeEvaluation(subjects, h);
    std::printf("    %8d %9d %10.1f ms %10.1f ms %8.1f\n", subjects, t.landmarks,
                1e3 * t.evaluation, 1e3 * t.floor, t.evaluation / t.floor);
  }
  // The analysis of the model as a user runs it: the four quality measures and female vs male
  // with 10,000 permutations (target: the quality <= 120 s).
  Stopwatch analysisWall;
  const test::ProcessResult analysis =
      test::runProcess(TUBULAR_COMMAND, {"ssm", "analyze", output, folder + "/report",
                                         "--noPictures", "--threads", std::to_string(threads)});
  const double analysisSeconds = analysisWall.seconds();
  double qualitySeconds = -1.0;
  if (analysis.exitCode != 0)
  {
    std::printf("the analysis failed (exit %d): %s\n", analysis.exitCode, analysis.err.c_str());
  }
  else
  {
    std::printf("\ntubular ssm analyze: %.1f s wall\n", analysisSeconds);
    for (const auto& [name, stageSeconds] : stageTimes(analysis.out))
    {
      std::printf("    %-52s %8.2f\n", name.c_str(), stageSeconds);
      qualitySeconds = name == "model quality" ? stageSeconds : qualitySeconds;
    }
    std::printf("%s", analysis.out.substr(analysis.out.find("Analysis of")).c_str());
  }
  std::system(("rm -rf '" + folder + "'").c_str());
  const bool met = seconds <= 15 * 60.0 && memory <= 8.0 && analysis.exitCode == 0 &&
                   qualitySeconds >= 0.0 && qualitySeconds <= 120.0;
  std::printf("model quality of %d subjects: %.1f s (target <= 120 s)\n", count, qualitySeconds);
  std::printf("whole command %.1f min (target <= 15), %.2f GB (target <= 8): %s\n", seconds / 60.0,
              memory, met ? "targets met" : "TARGETS MISSED");
  return met ? 0 : 1;
}
