// What TubularSSM, its analysis and PlateDesign do with the folders a researcher's files make:
// an output folder is replaced only when it holds nothing but what the command wrote and no
// input; a model folder is one run's, whole, and says when it is not; outputs never land in an
// input; only regular files are read; the subject table selects; a repair that drops a part
// and a subject far outside the others are named; a file size limit is an error, not a signal.

#include "IO/Digest.h"
#include "IO/OutputFolder.h"
#include "IO/PhantomFiles.h"
#include "Phantoms/TubePhantoms.h"
#include "RunProcess.h"
#include "TubularSSMTestSupport.h"

#include <vtkFieldData.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <regex>
#include <set>
#include <sys/stat.h>
#include <sys/wait.h>

using namespace tubular;
using namespace tubular::test;
namespace fs = std::filesystem;

namespace
{

const std::vector<std::string> kQuick = {"--levels", "1",         "--maxIterations",
                                         "30",       "--threads", "2"};

ProcessResult build(const std::vector<std::string>& arguments)
{
  std::vector<std::string> all = {"ssm", "build"};
  all.insert(all.end(), arguments.begin(), arguments.end());
  all.insert(all.end(), kQuick.begin(), kQuick.end());
  return runProcess(TUBULAR_EXECUTABLE, all);
}

// `count` small feature tubes (1,200 vertices).
std::string tubes(const std::string& name, int count, std::uint64_t seed = 3)
{
  const std::string in = freshFolder(name);
  phantoms::FeatureTubeSpec spec;
  spec.count = count;
  spec.around = 20;
  spec.along = 60;
  spec.seed = seed;
  writeFeatureTubePopulation(in, spec);
  return in;
}

nlohmann::json json(const std::string& path)
{
  return nlohmann::json::parse(slurp(path));
}

// A process id that no process has: a child's, after it ended.
long deadProcessId()
{
  const pid_t child = ::fork();
  if (child == 0)
  {
    ::_exit(0);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  return child;
}

} // namespace

TEST(TubularSSMFolders, AnOutputFolderIsReplacedOnlyWhenItHoldsNothingButTheCommandsOwnFiles)
{
  const std::string in = tubes("own-in", 5);
  const std::string base = freshFolder("own-out"), model = base + "/model";
  ASSERT_EQ(build({in, model}).exitCode, 0);
  const auto manifest = readFolderManifest(model, ".tubularssm");
  ASSERT_TRUE(manifest);
  EXPECT_TRUE(manifest->complete);
  EXPECT_EQ(manifest->files.count("model.vtp"), 1u);
  EXPECT_EQ(manifest->files.count("corresponded/tube-05.vtp"), 1u);
  // A note of the user's in it: the rebuild is refused, naming it, and changes nothing.
  const std::string modelBefore = slurp(model + "/model.vtp");
  writeText(model + "/notes.txt", "my notes\n");
  ProcessResult r = build({in, model});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("notes.txt"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(model + "/notes.txt"), "my notes\n");
  EXPECT_EQ(slurp(model + "/model.vtp"), modelBefore);
  fs::remove(model + "/notes.txt");
  // A subject removed and the model rebuilt: nothing of it stays; the cache stays.
  fs::remove(in + "/tube-05.vtp");
  writeText(in + "/subjects.csv", "id,group\ntube-01,A\ntube-02,A\ntube-03,A\ntube-04,A\n");
  ASSERT_EQ(build({in, model}).exitCode, 0);
  for (const std::string& file : {"corresponded/tube-05.vtp", "subjects/tube-05.vtp",
                                  "stages/rigid/tube-05.vtp", "stages/level-1/tube-05.vtp"})
  {
    EXPECT_FALSE(fs::exists(model + "/" + file)) << file;
  }
  EXPECT_TRUE(fs::exists(model + "/corresponded/tube-04.vtp"));
  EXPECT_TRUE(fs::exists(model + "/cache/tube-01.vtp"));
  EXPECT_EQ(json(model + "/summary.json")["subjectsModelled"].get<int>(), 4);
  // A model inside an earlier report folder is an input of the analysis and of the plates: the
  // folder holding it is never replaced.
  const std::string report = base + "/report";
  fs::create_directory(report);
  fs::copy(model, report + "/model", fs::copy_options::recursive);
  r = runProcess(TUBULAR_EXECUTABLE,
                 {"ssm", "analyze", report + "/model", report, "--noPictures", "--noQuality"});
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("holds the input"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(report + "/model/model.vtp"));
  r = runProcess(TUBULAR_EXECUTABLE, {"plates", report + "/model", report, "--regionBox",
                                      "0,3,0.3,0.6", "--noPictures"});
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("holds the input"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(report + "/model/model.vtp"));
  // A report folder with a note of the user's is not replaced by a rerun either.
  const std::string analysis = base + "/analysis";
  ASSERT_EQ(runProcess(TUBULAR_EXECUTABLE,
                       {"ssm", "analyze", model, analysis, "--noPictures", "--noQuality"})
                .exitCode,
            0);
  writeText(analysis + "/notes.txt", "mine\n");
  r = runProcess(TUBULAR_EXECUTABLE,
                 {"ssm", "analyze", model, analysis, "--noPictures", "--noQuality"});
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("notes.txt"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(analysis + "/notes.txt"), "mine\n");
}

TEST(TubularSSMFolders, AReturnParameterFileIsNeverWrittenIntoAnInput)
{
  const std::string in = tubes("rpf-in", 4);
  const std::string base = freshFolder("rpf-out"), model = base + "/model";
  ASSERT_EQ(build({in, model}).exitCode, 0);
  const std::string modelBefore = slurp(model + "/model.vtp");
  const std::string subjectBefore = slurp(in + "/tube-01.vtp");
  const std::string tableBefore = slurp(in + "/subjects.csv");
  // Into the model folder (an input of the analysis), onto a subject file of the input folder,
  // onto the subject table, and into the output folder that the run replaces.
  ProcessResult r = runProcess(TUBULARSSMANALYSIS_EXECUTABLE,
                               {model, base + "/report", "--noPictures", "--noQuality",
                                "--returnparameterfile", model + "/model.vtp"});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("lies in the input folder"), std::string::npos) << r.err;
  for (const std::string& target : {in + "/tube-01.vtp", in + "/subjects.csv"})
  {
    r = runProcess(TUBULARSSM_EXECUTABLE,
                   {in, base + "/model2", "--levels", "0", "--returnparameterfile", target});
    EXPECT_EQ(r.exitCode, 2) << target;
    EXPECT_NE(r.err.find("lies in the input folder"), std::string::npos) << r.err;
  }
  fs::create_directory(base + "/model3");
  r = runProcess(TUBULARSSM_EXECUTABLE, {in, base + "/model3", "--levels", "0",
                                         "--returnparameterfile", base + "/model3/r.txt"});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("replaces whole"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(model + "/model.vtp"), modelBefore);
  EXPECT_EQ(slurp(in + "/tube-01.vtp"), subjectBefore);
  EXPECT_EQ(slurp(in + "/subjects.csv"), tableBefore);
}

TEST(TubularSSMFolders, AModelFolderIsWholeOrSaysItIsNotAndKilledRunsLeaveNothingBehind)
{
  const std::string in = tubes("whole-in", 4);
  const std::string base = freshFolder("whole-out"), model = base + "/model";
  ASSERT_EQ(build({in, model}).exitCode, 0);
  const auto analyze = [&](const std::string& folder)
  {
    return runProcess(TUBULAR_EXECUTABLE,
                      {"ssm", "analyze", folder, base + "/report", "--noPictures", "--noQuality"});
  };
  // A damaged corresponded file: found by its digest, named.
  const std::string corresponded = model + "/corresponded/tube-02.vtp";
  const std::string good = slurp(corresponded);
  std::string damaged = good;
  damaged[damaged.size() / 2] ^= 0x5a;
  writeText(corresponded, damaged);
  ProcessResult r = analyze(model);
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("tube-02.vtp' is damaged"), std::string::npos) << r.err;
  writeText(corresponded, good);
  // A matrix that is no rigid motion (NaN), its digest made to match: refused, no signal.
  {
    vtkSmartPointer<vtkPolyData> poly = readSurface(corresponded);
    vtkDataArray* m = poly->GetFieldData()->GetArray(arrays::SubjectToModel);
    ASSERT_NE(m, nullptr);
    m->SetComponent(0, 5, std::nan(""));
    writeSurface(poly, corresponded);
    auto manifest = *readFolderManifest(model, ".tubularssm");
    manifest.files["corresponded/tube-02.vtp"] = contentDigest(corresponded);
    writeFolderManifest(model, ".tubularssm", manifest);
    r = analyze(model);
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.err.find("is not a rotation"), std::string::npos) << r.err;
    r = runProcess(TUBULAR_EXECUTABLE, {"plates", model, base + "/plates", "--regionBox",
                                        "0,3,0.3,0.6", "--noPictures"});
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.err.find("is not a rotation"), std::string::npos) << r.err;
    writeText(corresponded, good);
    manifest.files["corresponded/tube-02.vtp"] = contentDigest(corresponded);
    writeFolderManifest(model, ".tubularssm", manifest);
  }
  // Values of model.vtp that the format cannot check (its digest made to match each time):
  // every reader refuses them, naming the file and the array.
  {
    const std::string modelFile = model + "/model.vtp";
    const std::string original = slurp(modelFile);
    const auto damage = [&](const std::function<void(vtkPolyData*)>& change)
    {
      vtkSmartPointer<vtkPolyData> poly = readSurface(modelFile);
      change(poly);
      writeSurface(poly, modelFile);
      auto manifest = *readFolderManifest(model, ".tubularssm");
      manifest.files["model.vtp"] = contentDigest(modelFile);
      writeFolderManifest(model, ".tubularssm", manifest);
    };
    const auto restore = [&]
    {
      writeText(modelFile, original);
      auto manifest = *readFolderManifest(model, ".tubularssm");
      manifest.files["model.vtp"] = contentDigest(modelFile);
      writeFolderManifest(model, ".tubularssm", manifest);
    };
    const auto fit = [&]
    {
      return runProcess(TUBULAR_EXECUTABLE,
                        {"ssm", "fit", model, in + "/tube-01.vtp", base + "/fit"});
    };
    struct Case
    {
      const char* what;
      std::function<void(vtkPolyData*)> change;
      const char* message;
    };
    const std::vector<Case> cases = {
        {"an infinite mode value",
         [](vtkPolyData* p) { p->GetPointData()->GetArray("Mode1")->SetComponent(7, 1, HUGE_VAL); },
         "array Mode1 holds non-finite values"},
        {"a mode scaled (bytes changed inside a compressed block)",
         [](vtkPolyData* p)
         {
           vtkDataArray* a = p->GetPointData()->GetArray("Mode2");
           for (vtkIdType k = 0; k < a->GetNumberOfTuples(); ++k)
           {
             a->SetComponent(k, 0, 3.0 * a->GetComponent(k, 0));
           }
         },
         "array Mode2 has squared length"},
        {"a missing mode", [](vtkPolyData* p) { p->GetPointData()->RemoveArray("Mode3"); },
         "array Mode3 is missing"},
        {"a negative variance",
         [](vtkPolyData* p)
         { p->GetFieldData()->GetArray(arrays::Variances)->SetComponent(1, 0, -1.0); },
         "is not positive and non-increasing (value 2"},
        {"a NaN variance",
         [](vtkPolyData* p)
         { p->GetFieldData()->GetArray(arrays::Variances)->SetComponent(0, 0, std::nan("")); },
         "is not positive and non-increasing (value 1"},
        {"an id that leaves the folder",
         [](vtkPolyData* p)
         {
           vtkStringArray::SafeDownCast(p->GetFieldData()->GetAbstractArray(arrays::SubjectIds))
               ->SetValue(0, "../../outside/x");
         },
         "which is not a plain file name"},
    };
    for (const Case& c : cases)
    {
      damage(c.change);
      for (const ProcessResult& run : {analyze(model), fit()})
      {
        EXPECT_EQ(run.exitCode, 1) << c.what << "\n" << run.err;
        EXPECT_NE(run.err.find("model.vtp': its array"), std::string::npos) << c.what << run.err;
        EXPECT_NE(run.err.find(c.message), std::string::npos) << c.what << "\n" << run.err;
      }
      EXPECT_FALSE(fs::exists(base + "/fit")) << c.what;
      restore();
    }
    ASSERT_EQ(fit().exitCode, 0);
  }
  // A folder whose run did not finish says so to every reader.
  {
    auto manifest = *readFolderManifest(model, ".tubularssm");
    manifest.complete = false;
    writeFolderManifest(model, ".tubularssm", manifest);
    r = analyze(model);
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.err.find("is incomplete"), std::string::npos) << r.err;
    manifest.complete = true;
    writeFolderManifest(model, ".tubularssm", manifest);
  }
  // A run killed between its two renames: the model moved aside comes back at the next run,
  // and what killed runs staged is cleared.
  const long dead = deadProcessId();
  fs::rename(model, model + ".old-" + std::to_string(dead));
  fs::create_directory(model + ".partial-" + std::to_string(dead));
  writeText(model + ".partial-" + std::to_string(dead) + "/model.vtp", "half\n");
  r = analyze(model);
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(fs::exists(model + "/model.vtp"));
  EXPECT_FALSE(fs::exists(model + ".old-" + std::to_string(dead)));
  EXPECT_FALSE(fs::exists(model + ".partial-" + std::to_string(dead)));
  // A file size limit: an error naming the cause, exit 2, no signal, nothing left behind.
  const std::string limited = base + "/limited";
  r = runProcess("bash", {"-c", "ulimit -f 8; exec '" + std::string(TUBULAR_EXECUTABLE) +
                                    "' ssm build '" + in + "' '" + limited + "' --levels 0"});
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find("File too large"), std::string::npos) << r.err;
  for (const auto& entry : fs::recursive_directory_iterator(base))
  {
    const std::string name = entry.path().filename().string();
    EXPECT_EQ(name.find(".partial-"), std::string::npos) << entry.path();
  }
  EXPECT_FALSE(fs::exists(limited + "/model.vtp"));
}

TEST(TubularSSMFolders, OnlyRegularFilesAreReadAndTheTableSelectsTheSubjects)
{
  const std::string in = tubes("regular-in", 5);
  ASSERT_EQ(::mkfifo((in + "/tube-09.vtp").c_str(), 0600), 0);
  fs::create_symlink("/dev/zero", in + "/zeros.stl");
  // The table leaves tube-05 out.
  writeText(in + "/subjects.csv", "id,group\ntube-01,A\ntube-02,B\ntube-03,A\ntube-04,B\n");
  const std::string out = freshFolder("regular-out") + "/model";
  const ProcessResult r =
      runProcess("timeout", {"120", TUBULAR_EXECUTABLE, "ssm", "build", in, out, "--levels", "0"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const nlohmann::json summary = json(out + "/summary.json");
  EXPECT_EQ(summary["subjectsModelled"].get<int>(), 4);
  EXPECT_EQ(summary["notInTable"], nlohmann::json::array({"tube-05.vtp"}));
  EXPECT_EQ(summary["unreadableEntries"], nlohmann::json::array({"tube-09.vtp", "zeros.stl"}));
  EXPECT_NE(r.err.find("'tube-05.vtp' of the input folder is not in the subject table"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("'tube-09.vtp' in the input folder is not a regular file"),
            std::string::npos)
      << r.err;
  // A FIFO given to the fit: refused at once.
  const ProcessResult fit =
      runProcess("timeout", {"60", TUBULAR_EXECUTABLE, "ssm", "fit", out, in + "/tube-09.vtp",
                             freshFolder("regular-fit") + "/fit"});
  EXPECT_EQ(fit.exitCode, 1) << fit.err;
  EXPECT_NE(fit.err.find("is a named pipe (FIFO), not a file"), std::string::npos) << fit.err;
}

TEST(TubularSSMFolders, ARepairThatDropsAPartAndASubjectFarOutsideTheOthersAreNamed)
{
  // Closed bone-like surfaces of 140-160 mm; one with a separate ball 40 mm away (the repair
  // keeps one component), and one that is half again as large as the others.
  const std::string in = freshFolder("drop-in");
  for (int i = 0; i < 8; ++i)
  {
    TriangleMesh bone = phantoms::boneLikeSurface(140.0 + 2.7 * i, 3000);
    if (i == 7)
    {
      bone.V *= 1.5;
    }
    if (i == 2)
    {
      TriangleMesh ball = phantoms::boneLikeSurface(20.0, 400);
      ball.V.col(0).array() += 60.0;
      TriangleMesh both;
      both.V.resize(bone.vertexCount() + ball.vertexCount(), 3);
      both.V << bone.V, ball.V;
      both.F.resize(bone.faceCount() + ball.faceCount(), 3);
      both.F << bone.F, (ball.F.array() + bone.vertexCount()).matrix();
      bone = both;
    }
    writeSurface(toPolyData(bone), in + "/bone-" + std::to_string(i + 1) + ".vtp");
  }
  const std::string out = freshFolder("drop-out") + "/model";
  const ProcessResult r = build({in, out});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const nlohmann::json summary = json(out + "/summary.json");
  const nlohmann::json& repair = summary["subjects"]["bone-3"]["repair"];
  EXPECT_EQ(repair["droppedComponents"].get<int>(), 1) << repair.dump();
  EXPECT_GT(repair["inputToRepairedMaxDistance"].get<double>(), 20.0);
  EXPECT_NE(r.err.find("subject bone-3: the repair kept one surface and dropped 1 of its 2"),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(summary["subjects"]["bone-8"]["outlier"]["outlier"].get<bool>())
      << summary["subjects"]["bone-8"].dump();
  EXPECT_NE(r.err.find("subject bone-8 lies far outside the others"), std::string::npos) << r.err;
  for (int i : {1, 2, 4, 5, 6, 7})
  {
    const std::string id = "bone-" + std::to_string(i);
    EXPECT_FALSE(summary["subjects"][id]["outlier"]["outlier"].get<bool>()) << id;
  }
  // The run ends with one line that says how it went: the repair with its reason, and the
  // stages that stopped at the 30-iteration cap of this quick run (level 1 of 8 bones does
  // not converge in 30 iterations), which summary.json and stderr also name.
  const std::string reason = summary["subjects"]["bone-3"]["repairReason"].get<std::string>();
  EXPECT_NE(
      r.out.find("Summary: 8 of 8 subjects modelled, 1 repaired (" + reason + "; mean distance "),
      std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("subjectsRepaired = 1"), std::string::npos) << r.out;
  std::vector<std::string> capped;
  for (const auto& stage : summary["stages"])
  {
    if (stage["stop"] == "iteration limit")
    {
      capped.push_back(stage["name"]);
    }
  }
  EXPECT_EQ(summary["stagesAtIterationLimit"].get<std::vector<std::string>>(), capped);
  ASSERT_FALSE(capped.empty()) << "level 1 converged in 30 iterations: the case does not test";
  EXPECT_FALSE(summary["converged"].get<bool>());
  EXPECT_NE(r.out.find("converged = false"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(std::to_string(capped.size()) + " of " +
                       std::to_string(summary["stages"].size()) +
                       " stages stopped at the iteration limit (30): not converged"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.err.find("the optimization did not converge: " + capped.front()), std::string::npos)
      << r.err;
  // The mean's length in mm (the bones are 140-159 mm, one of them 1.5 times as long: 150-164 mm
  // over the eight, less what the openings take at each end), beside the length in radii.
  EXPECT_GT(summary["meanLengthMm"].get<double>(), 120.0);
  EXPECT_LT(summary["meanLengthMm"].get<double>(), 165.0);
  EXPECT_GT(summary["meanLengthMm"].get<double>(), 3.0 * summary["meanLength"].get<double>());
  EXPECT_TRUE(summary.contains("descriptionLengthNote"));
  // The analysis report names the outlier in its table of every subject's distance.
  const std::string report = freshFolder("drop-report") + "/report";
  const ProcessResult analysis =
      runProcess(TUBULAR_EXECUTABLE, {"ssm", "analyze", out, report, "--noPictures", "--noQuality",
                                      "--permutations", "99"});
  ASSERT_EQ(analysis.exitCode, 0) << analysis.err;
  std::ifstream page(report + "/index.html");
  const std::string html((std::istreambuf_iterator<char>(page)), std::istreambuf_iterator<char>());
  EXPECT_NE(html.find("1 of 8 subjects lie outside"), std::string::npos);
  const std::regex outlier("<td>bone-8</td>(<td>[^<]*</td>){2}<td><b>outlier</b></td>");
  EXPECT_TRUE(std::regex_search(html, outlier)) << html;
  EXPECT_FALSE(std::regex_search(html, std::regex("<td>bone-2</td>(<td>[^<]*</td>){2}<td><b>")));
}

TEST(TubularSSMFolders, TheCacheServesOnlyWhatItHoldsAndADamagedEntryIsPreparedAgain)
{
  const std::string in = tubes("cache-in", 5);
  const std::string out = freshFolder("cache-out") + "/model";
  const auto fromCache = [&]()
  {
    const nlohmann::json summary = json(out + "/summary.json");
    std::set<std::string> cached;
    for (const auto& [id, report] : summary["subjects"].items())
    {
      if (report["fromCache"].get<bool>())
      {
        cached.insert(id);
      }
    }
    return cached;
  };
  const std::set<std::string> all = {"tube-01", "tube-02", "tube-03", "tube-04", "tube-05"};
  ASSERT_EQ(build({in, out}).exitCode, 0);
  EXPECT_TRUE(fromCache().empty());
  ASSERT_EQ(build({in, out}).exitCode, 0);
  EXPECT_EQ(fromCache(), all);
  // A file's content, a side, an end point and a setting each make their subjects new.
  {
    TriangleMesh moved = toTriangleMesh(readSurface(in + "/tube-01.vtp")); // the same tube,
    moved.V.col(2).array() += 5.0;                                         // moved 5 mm
    writeSurface(toPolyData(moved), in + "/tube-01.vtp");
  }
  writeText(in + "/subjects.csv", "id,side,group,first_end\ntube-01,R,A,\ntube-02,L,A,\n"
                                  "tube-03,R,A,\"" +
                                      std::string("0 0 0") + "\"\ntube-04,R,A,\ntube-05,R,A,\n");
  ASSERT_EQ(build({in, out}).exitCode, 0);
  EXPECT_EQ(fromCache(), (std::set<std::string>{"tube-04", "tube-05"}));
  // A damaged entry (bytes changed where the format cannot tell, or cut short) is prepared
  // again, and the model is the one a fresh run makes.
  const std::string entry = out + "/cache/tube-05.vtp";
  std::string bytes = slurp(entry);
  bytes[bytes.size() - bytes.size() / 3] ^= 0x20;
  writeText(entry, bytes);
  writeText(out + "/cache/tube-04.vtp", slurp(out + "/cache/tube-04.vtp").substr(0, 900));
  ASSERT_EQ(build({in, out}).exitCode, 0);
  EXPECT_EQ(fromCache(), (std::set<std::string>{"tube-01", "tube-02", "tube-03"}));
  const std::string fresh = freshFolder("cache-fresh") + "/model";
  ASSERT_EQ(build({in, fresh}).exitCode, 0);
  EXPECT_EQ(slurp(out + "/model.vtp"), slurp(fresh + "/model.vtp"));
  // A setting: every subject new.
  ASSERT_EQ(runProcess(TUBULAR_EXECUTABLE, {"ssm", "build", in, out, "--levels", "0", "--method",
                                            "conformal", "--threads", "2"})
                .exitCode,
            0);
  EXPECT_TRUE(fromCache().empty());
}

// One run at a time in an output folder: a second one refuses at once, naming the first, and
// changes nothing; once the first is done, the folder is free again.
TEST(TubularSSMFolders, ASecondRunIntoAFolderInUseRefusesNamingTheFirst)
{
  const std::string in = tubes("lock-in", 4);
  const std::string base = freshFolder("lock-out"), model = base + "/model";
  ASSERT_EQ(build({in, model}).exitCode, 0);
  const std::string modelBytes = slurp(model + "/model.vtp");
  {
    const FolderLock first(model, "an earlier TubularSSM");
    const ProcessResult second = build({in, model});
    EXPECT_EQ(second.exitCode, 2) << second.err;
    EXPECT_NE(second.err.find("output folder '" + model +
                              "' is being written by another run (an earlier TubularSSM, "
                              "process " +
                              std::to_string(::getpid()) + ")"),
              std::string::npos)
        << second.err;
    EXPECT_EQ(slurp(model + "/model.vtp"), modelBytes);
    const FolderLock report(base + "/report", "an earlier analysis");
    const ProcessResult analysis =
        runProcess(TUBULAR_EXECUTABLE,
                   {"ssm", "analyze", model, base + "/report", "--noPictures", "--noQuality"});
    EXPECT_NE(analysis.exitCode, 0);
    EXPECT_NE(analysis.err.find("an earlier analysis, process"), std::string::npos) << analysis.err;
    EXPECT_FALSE(fs::exists(base + "/report"));
  }
  EXPECT_EQ(build({in, model}).exitCode, 0);
  for (const auto& entry : fs::directory_iterator(base))
  {
    EXPECT_EQ(entry.path().filename().string().find(".lock"), std::string::npos)
        << entry.path() << " was left behind";
  }
}

// The analysis reads a subject table as TubularSSM does: a UTF-8 byte order mark, tabs, ids
// that look like numbers ("001"); a row naming no subject of the model, and a subject named
// twice, are errors naming the line.
TEST(TubularSSMFolders, TheAnalysisReadsTheSubjectTableAsTheBuildDoes)
{
  std::string in = tubes("table-in", 5);
  // Ids that a number parser would turn into 1, 2, ...
  std::string table = "id,group\n";
  for (int i = 1; i <= 5; ++i)
  {
    const std::string from =
        in + "/" + std::string(i < 10 ? "tube-0" : "tube-") + std::to_string(i) + ".vtp";
    fs::rename(from, in + "/00" + std::to_string(i) + ".vtp");
    table += "00" + std::to_string(i) + ",A\n";
  }
  writeText(in + "/subjects.csv", table);
  const std::string base = freshFolder("table-out"), model = base + "/model";
  ASSERT_EQ(build({in, model}).exitCode, 0);
  const auto analyze = [&](const std::string& text, const std::string& name)
  {
    const std::string path = base + "/" + name;
    writeText(path, text);
    fs::remove_all(base + "/report");
    return runProcess(TUBULAR_EXECUTABLE, {"ssm", "analyze", model, base + "/report",
                                           "--noPictures", "--noQuality", "--subjectTable", path});
  };
  // Two groups of unequal size, 2 and 3, from a TSV with a byte order mark.
  ProcessResult r = analyze("\xEF\xBB\xBFid\tgroup\n001\tearly\n002\tlate\n003\tearly\n"
                            "004\tlate\n005\tlate\n",
                            "groups.tsv");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const nlohmann::json summary = json(base + "/report/summary.json");
  ASSERT_EQ(summary["comparisons"].size(), 1u) << summary.dump();
  const auto& comparison = summary["comparisons"][0];
  EXPECT_EQ(comparison["groups"], nlohmann::json({"early", "late"}));
  EXPECT_EQ(comparison["subjects"], nlohmann::json({2, 3}));
  // A row that names no subject of the model.
  r = analyze("id,group\n001,early\n006,late\n", "unknown.csv");
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("unknown.csv', line 3: subject '006' is not in the model"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(base + "/report"));
  // A subject named twice.
  r = analyze("id,group\n001,early\n002,late\n001,late\n", "twice.csv");
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("twice.csv', line 4: subject '001' appears twice"), std::string::npos)
      << r.err;
  // A folder given as the table.
  fs::create_directory(base + "/folder.csv");
  r = runProcess(TUBULAR_EXECUTABLE, {"ssm", "analyze", model, base + "/report", "--noPictures",
                                      "--noQuality", "--subjectTable", base + "/folder.csv"});
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("is a folder; give the table's file"), std::string::npos) << r.err;
}
