// What every command promises about the user's files, tried the way the sweep of bad inputs
// found them broken: an output never overwrites an input or another output, nothing is written
// when a run fails or is interrupted, rendering without a display is refused before any work,
// and numbers out of range are refused instead of wrapping.
#include "IO/MeshConversion.h"
#include "IO/MeshIO.h"
#include "Phantoms/DefectPhantoms.h"
#include "Phantoms/TubePhantoms.h"
#include "RunProcess.h"
#include "ScratchFiles.h"

#include <vtkPolyData.h>

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <string>
#include <sys/stat.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

using namespace tubular;
namespace fs = std::filesystem;

namespace
{

const std::string kTubular = TUBULAR_COMMAND;
const std::string kCylParam = CYLPARAM_EXECUTABLE;
const std::string kVirtualDissection = VIRTUALDISSECTION_EXECUTABLE;
const std::string kSegment = SEGMENT_EXECUTABLE;

// A fresh folder for one test, with a parameterizable tube in it.
class CommandSafety : public ::testing::Test
{
protected:
  void SetUp() override
  {
    folder_ = test::scratchPath("tubular-commands",
                                ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(folder_);
    fs::create_directories(folder_);
    tube_ = path("tube.vtp");
    writeSurface(toPolyData(phantoms::curvedVessel(3.0, 30.0, 24, 40)), tube_);
    tubeBytes_ = test::fileBytes(tube_);
  }
  void TearDown() override { fs::remove_all(folder_); }

  std::string path(const std::string& name) const { return folder_ + "/" + name; }

  // The files of the folder other than those named.
  std::vector<std::string> filesBesides(const std::vector<std::string>& names) const
  {
    std::vector<std::string> others;
    for (const auto& entry : fs::directory_iterator(folder_))
    {
      const std::string name = entry.path().filename().string();
      if (std::find(names.begin(), names.end(), name) == names.end())
      {
        others.push_back(name);
      }
    }
    return others;
  }

  // A refused run: exit `code`, the last line of stderr holding `reason`, the tube unchanged
  // and no file written.
  void expectRefused(const test::ProcessResult& result, int code, const std::string& reason,
                     const std::vector<std::string>& inputs = {"tube.vtp"})
  {
    EXPECT_EQ(result.exitCode, code) << result.err;
    std::string last = result.err;
    while (!last.empty() && last.back() == '\n')
    {
      last.pop_back();
    }
    last = last.substr(last.find_last_of('\n') + 1);
    EXPECT_NE(last.find(reason), std::string::npos) << result.err;
    EXPECT_EQ(test::fileBytes(tube_), tubeBytes_) << "the input changed";
    EXPECT_EQ(filesBesides(inputs), std::vector<std::string>()) << result.err;
  }

  std::string folder_, tube_, tubeBytes_;
};

} // namespace

TEST_F(CommandSafety, TheReturnParameterFileIsNeverAnInput)
{
  for (const std::string& program : {kCylParam, kVirtualDissection})
  {
    expectRefused(
        test::runProcess(program, {tube_, path("out.vtp"), "--returnparameterfile", tube_}), 2,
        "the return parameter file '" + tube_ + "' is the input file");
  }
}

TEST_F(CommandSafety, AnOutputIsNeverTheInputUnderAnyName)
{
  fs::create_symlink(tube_, path("link.vtp"));
  fs::create_hard_link(tube_, path("hard.vtp"));
  const std::vector<std::string> inputs = {"tube.vtp", "link.vtp", "hard.vtp"};
  const std::string dotted = folder_ + "/./tube.vtp";
  const std::vector<std::vector<std::string>> commands = {
      {"unfold", tube_, dotted},
      {"unfold", tube_, path("flat.vtp"), "--centerlineModel", dotted},
      {"param", tube_, path("link.vtp")},
      {"param", tube_, path("hard.vtp")},
      {"param", tube_, path("out.vtp"), "--displayModel",
       folder_ + "/../" + fs::path(folder_).filename().string() + "/tube.vtp"},
  };
  for (const auto& arguments : commands)
  {
    expectRefused(test::runProcess(kTubular, arguments), 2, "is the input file", inputs);
  }
}

TEST_F(CommandSafety, TwoOutputsAreNeverOneFile)
{
  expectRefused(test::runProcess(kTubular, {"param", tube_, path("out.vtp"), "--displayModel",
                                            folder_ + "/./out.vtp"}),
                2, "are the same file");
  expectRefused(test::runProcess(kTubular, {"unfold", tube_, path("flat.vtp"), "--flatImage",
                                            path("view.png"), "--cameraImage", path("view.png"),
                                            "--query-pixel", "10,10"}),
                2, "are the same file");
  // Two equal candidate thresholds would write one surface twice (refused before the image
  // is read, so any file does as the image).
  test::writeFileBytes(path("ct.nrrd"), "NRRD0004\n");
  expectRefused(
      test::runProcess(kSegment, {path("ct.nrrd"), path("bone.vtp"), "--candidates", "700,700"}), 2,
      "are the same file", {"tube.vtp", "ct.nrrd"});
}

TEST_F(CommandSafety, AnOutputInAMissingFolderOrOnAFolderIsRefused)
{
  fs::create_directories(path("taken.vtp"));
  expectRefused(test::runProcess(kTubular, {"param", tube_, path("taken.vtp")}), 2, "is a folder",
                {"tube.vtp", "taken.vtp"});
  expectRefused(test::runProcess(kTubular, {"param", tube_, path("missing/out.vtp")}), 2,
                "does not exist", {"tube.vtp", "taken.vtp"});
}

TEST_F(CommandSafety, AFailureAfterTheUnfoldingWritesNothing)
{
  // The unfolding succeeds; the overlay, the query and the picture fail afterwards.
  expectRefused(test::runProcess(kTubular, {"unfold", tube_, path("flat.vtp"), "--flatImage",
                                            path("flat.png"), "--overlay", "NoSuchArray"}),
                1, "NoSuchArray");
  expectRefused(
      test::runProcess(kTubular, {"unfold", tube_, path("flat.vtp"), "--centerline",
                                  path("line.mrk.json"), "--query-pixel", "100000,100000"}),
      1, "pixel");
}

TEST_F(CommandSafety, RenderingWithoutADisplayIsRefusedBeforeAnyWork)
{
  const auto withoutDisplay = [](const std::string& program, std::vector<std::string> arguments)
  {
    arguments.insert(arguments.begin(), {"-u", "DISPLAY", program});
    return test::runProcess("env", arguments);
  };
  expectRefused(withoutDisplay(kVirtualDissection,
                               {"--flatImage", path("flat.png"), tube_, path("flat.vtp")}),
                1, "xvfb-run -a");
  expectRefused(withoutDisplay(kTubular, {"demo", path("demo")}), 1, "DISPLAY is not set");
  // What does not render needs no display.
  const test::ProcessResult unfolded =
      withoutDisplay(kTubular, {"unfold", tube_, path("flat.vtp")});
  EXPECT_EQ(unfolded.exitCode, 0) << unfolded.err;
  EXPECT_TRUE(fs::exists(path("flat.vtp")));
}

TEST_F(CommandSafety, AMissingInputIsNamedBeforeAnyWork)
{
  expectRefused(test::runProcess(kCylParam, {path("nothing.vtp"), path("out.vtp")}), 2,
                "input '" + path("nothing.vtp") + "': no such file or folder");
}

TEST_F(CommandSafety, NumbersOutOfRangeAreRefusedInsteadOfWrapping)
{
  test::writeFileBytes(path("ct.nrrd"), "NRRD0004\n");
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"param", tube_, path("out.vtp"), "--method", "conformal", "--pinVertices",
        "99999999999999999999", "--pinPositions", "0,0"},
       "from 0 to 2147483647"},
      {{"unfold", tube_, path("flat.vtp"), "--imageWidth", "4294967297"}, "from 0 to 16384"},
      {{"unfold", tube_, path("flat.vtp"), "--imageWidth", "100000"}, "from 0 to 16384"},
      {{"segment", path("ct.nrrd"), path("out.vtp"), "--smoothing", "-3"}, "from -1 to 1"},
      {{"segment", path("ct.nrrd"), path("out.vtp"), "--smoothing", "-0.5"},
       "or -1 for the preset's"},
      {{"segment", path("ct.nrrd"), path("out.vtp"), "--targetTriangles", "-5"},
       "from 0 to 2147483647"},
      {{"phantom", "colon", path("colon.vtp"), "4294967297"}, "from 100 to 20000000"},
      {{"phantom", "colon", path("colon.vtp"), "abc"}, "from 100 to 20000000"},
      {{"segment", path("ct.nrrd"), path("out.vtp"), "--taggedFluid", "abc"},
       "--taggedFluid expects a value in HU"},
      {{"phantom", "ct-colon", path("ct2.nrrd"), "--fluid", "99"}, "from 0 to 20"},
      {{"phantom", "ct-colon", path("ct2.nrrd"), "--wet"}, "unknown option '--wet'"},
  };
  for (const auto& [arguments, reason] : cases)
  {
    expectRefused(test::runProcess(kTubular, arguments), 2, reason, {"tube.vtp", "ct.nrrd"});
  }
}

TEST_F(CommandSafety, AClosedSurfaceIsPointedToOpenEndsOnlyWhenItWasNotAsked)
{
  writeSurface(toPolyData(phantoms::boneLikeSurface(100.0, 3000)), path("closed.vtp"));
  const test::ProcessResult plain =
      test::runProcess(kTubular, {"param", path("closed.vtp"), path("out.vtp")});
  EXPECT_NE(plain.err.find("--openEnds"), std::string::npos) << plain.err;
  writeSurface(toPolyData(phantoms::torus()), path("torus.vtp"));
  // Refused for its handle (the repair is off), and nothing says to open what was to be opened.
  const test::ProcessResult asked = test::runProcess(
      kTubular, {"param", path("torus.vtp"), path("out.vtp"), "--openEnds", "--noRepair"});
  EXPECT_NE(asked.exitCode, 0);
  EXPECT_NE(asked.err.find("genus 1"), std::string::npos) << asked.err;
  EXPECT_EQ(asked.err.find("set OpenEnds"), std::string::npos) << asked.err;
  EXPECT_EQ(asked.err.find("open it at both ends"), std::string::npos) << asked.err;
  EXPECT_FALSE(fs::exists(path("out.vtp")));
}

TEST_F(CommandSafety, AnInterruptedRunExitsWithoutAPartialOutput)
{
  // Large enough that the run is still going when it is interrupted.
  phantoms::ColonSpec spec;
  spec.vertexCount = 300000;
  writeSurface(toPolyData(phantoms::colonPhantom(spec).mesh), path("colon.vtp"));
  const std::string colon = test::fileBytes(path("colon.vtp"));
  for (const int signal : {SIGINT, SIGTERM})
  {
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0)
    {
      const std::string input = path("colon.vtp"), output = path("out.vtp");
      execl(kTubular.c_str(), kTubular.c_str(), "param", input.c_str(), output.c_str(),
            static_cast<char*>(nullptr));
      _exit(127);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(700));
    kill(child, signal);
    int status = 0;
    waitpid(child, &status, 0);
    ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
    EXPECT_EQ(WEXITSTATUS(status), 128 + signal);
    EXPECT_EQ(filesBesides({"tube.vtp", "colon.vtp"}), std::vector<std::string>());
    EXPECT_EQ(test::fileBytes(path("colon.vtp")), colon);
  }
}

// A writer killed with SIGKILL cannot remove its temporary file: the next writer of the same
// output removes the dead process's, and leaves a running process's and other outputs' alone.
TEST_F(CommandSafety, WhatKilledWritersLeftIsRemovedByTheNextWriterOfThatFile)
{
  const pid_t dead = fork();
  ASSERT_GE(dead, 0);
  if (dead == 0)
  {
    _exit(0);
  }
  int status = 0;
  waitpid(dead, &status, 0);
  const std::string deadPartial = ".partial-" + std::to_string(dead) + "-out.vtp";
  const std::string livePartial = ".partial-" + std::to_string(::getpid()) + "-out.vtp";
  const std::string otherPartial = ".partial-" + std::to_string(dead) + "-other.vtp";
  for (const std::string& name : {deadPartial, livePartial, otherPartial})
  {
    test::writeFileBytes(path(name), "half a file");
  }
  const test::ProcessResult r = test::runProcess(kTubular, {"param", tube_, path("out.vtp")});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_FALSE(fs::exists(path(deadPartial)));
  EXPECT_TRUE(fs::exists(path(livePartial)));
  EXPECT_TRUE(fs::exists(path(otherPartial)));
}

// What a path is when it is no readable file, named for every kind, before any work.
TEST_F(CommandSafety, AnInputThatIsNoReadableFileSaysWhatItIs)
{
  fs::create_symlink("nowhere.vtp", path("dangling.vtp"));
  fs::create_symlink("loop.vtp", path("loop.vtp"));
  ASSERT_EQ(::mkfifo(path("pipe.vtp").c_str(), 0600), 0);
  fs::create_directory(path("folder.vtp"));
  const std::pair<std::string, std::string> cases[] = {
      {"dangling.vtp", "is a symbolic link to 'nowhere.vtp', which does not exist"},
      {"loop.vtp", "is a loop of symbolic links"},
      {"pipe.vtp", "is a named pipe (FIFO), not a file"},
      {"folder.vtp", "is a folder, not a file"},
  };
  for (const auto& [name, reason] : cases)
  {
    for (const std::string& program : {kTubular, kCylParam})
    {
      const std::vector<std::string> arguments =
          program == kTubular ? std::vector<std::string>{"param", path(name), path("out.vtp")}
                              : std::vector<std::string>{path(name), path("out.vtp")};
      const test::ProcessResult r =
          test::runProcess("timeout",
                           [&]
                           {
                             std::vector<std::string> all = {"30", program};
                             all.insert(all.end(), arguments.begin(), arguments.end());
                             return all;
                           }());
      EXPECT_NE(r.exitCode, 0) << name;
      EXPECT_NE(r.exitCode, 124) << name << ": timed out (the FIFO was opened)";
      EXPECT_NE(r.err.find("'" + path(name) + "': " + reason), std::string::npos) << name << "\n"
                                                                                  << r.err;
      EXPECT_FALSE(fs::exists(path("out.vtp"))) << name;
    }
  }
}
