// The TubularSSM Slicer CLI and `tubular ssm build`: its description, exit codes (0 all
// modelled, 1 some skipped, >= 2 no model), the progress protocol, return parameters and
// refusals.

#include "IO/PhantomFiles.h"
#include "RunProcess.h"
#include "TubularSSMTestSupport.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <regex>

using namespace tubular;
using namespace tubular::test;
namespace fs = std::filesystem;

namespace
{

// Three label maps and a broken surface file.
std::string smallPopulation(const std::string& name, bool withBroken)
{
  const std::string in = freshFolder(name);
  writeClaviclePopulation(in, 3, 1.5);
  if (withBroken)
  {
    writeText(
        in + "/broken.vtk",
        "# vtk DataFile Version 3.0\nbroken\nASCII\nDATASET POLYDATA\nPOINTS 9000000 float\n");
    writeText(in + "/subjects.csv", slurp(in + "/subjects.csv") + "broken,R,female,9\n");
  }
  return in;
}

const std::vector<std::string> kQuick = {"--levels", "1",         "--maxIterations",
                                         "40",       "--threads", "2"};

std::vector<std::string> withQuick(std::vector<std::string> arguments)
{
  arguments.insert(arguments.end(), kQuick.begin(), kQuick.end());
  return arguments;
}

} // namespace

TEST(TubularSSMCli, DescribesItselfAsSlicerExpects)
{
  const ProcessResult r = runProcess(TUBULARSSM_EXECUTABLE, {"--xml"});
  ASSERT_EQ(r.exitCode, 0);
  // The input folder is the first input of a file type at index 0, the output folder the first
  // output at index 1; the subject table is the only input <file>.
  const std::regex input("<directory>\\s*<name>inputFolder</name>[\\s\\S]*?<channel>input</"
                         "channel>\\s*<index>0</index>");
  const std::regex output("<directory>\\s*<name>outputFolder</name>[\\s\\S]*?<channel>output</"
                          "channel>\\s*<index>1</index>");
  EXPECT_TRUE(std::regex_search(r.out, input));
  EXPECT_TRUE(std::regex_search(r.out, output));
  EXPECT_NE(r.out.find("<file fileExtensions=\".csv,.tsv\">\n      <name>subjectTable</name>"),
            std::string::npos);
  // In document order, the parameters of a file type: the first input is inputFolder, the first
  // output outputFolder, and subjectTable is the only input <file>.
  const std::regex typed(
      "<(directory|file|table|pointfile|geometry|image)[ >][\\s\\S]*?<name>(\\w+)</name>"
      "[\\s\\S]*?<channel>(\\w+)</channel>");
  std::vector<std::string> inputs, outputs, inputFiles;
  for (auto it = std::sregex_iterator(r.out.begin(), r.out.end(), typed);
       it != std::sregex_iterator(); ++it)
  {
    ((*it)[3] == "input" ? inputs : outputs).push_back((*it)[2]);
    if ((*it)[1] == "file" && (*it)[3] == "input")
    {
      inputFiles.push_back((*it)[2]);
    }
  }
  ASSERT_FALSE(inputs.empty());
  ASSERT_FALSE(outputs.empty());
  EXPECT_EQ(inputs.front(), "inputFolder");
  EXPECT_EQ(outputs.front(), "outputFolder");
  EXPECT_EQ(inputFiles, std::vector<std::string>{"subjectTable"});
}

TEST(TubularSSMCli, ExitCodesSayWhatWasModelled)
{
  // Every subject modelled: 0, with Slicer's progress protocol and the return parameters.
  const std::string all = smallPopulation("cli-all", false);
  const std::string out = freshFolder("cli-all-out") + "/model";
  const std::string returned = freshFolder("cli-all-ret") + "/results.txt";
  ProcessResult r =
      runProcess(TUBULARSSM_EXECUTABLE, withQuick({all, out, "--returnparameterfile", returned}));
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("<filter-start>"), std::string::npos);
  EXPECT_NE(r.out.find("<filter-progress>"), std::string::npos);
  EXPECT_NE(r.out.find("<filter-end>"), std::string::npos);
  EXPECT_TRUE(fs::exists(out + "/model.vtp"));
  const std::string results = slurp(returned);
  EXPECT_NE(results.find("subjectsModelled = 3"), std::string::npos) << results;
  EXPECT_NE(results.find("subjectsSkipped = 0"), std::string::npos) << results;
  // One subject skipped: 1, the model written, the subject named.
  const std::string some = smallPopulation("cli-some", true);
  const std::string out2 = freshFolder("cli-some-out") + "/model";
  r = runProcess(TUBULAR_EXECUTABLE, withQuick({"ssm", "build", some, out2}));
  EXPECT_EQ(r.exitCode, 1) << r.err;
  EXPECT_TRUE(fs::exists(out2 + "/model.vtp"));
  EXPECT_NE(r.out.find("broken:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Times:"), std::string::npos);
  // The Slicer CLI (what Slicer and the viewer run) names the skipped subject and why on stderr
  // and in a return parameter.
  const std::string out2b = freshFolder("cli-some-out-cli") + "/model";
  const std::string returned2 = freshFolder("cli-some-ret") + "/results.txt";
  r = runProcess(TUBULARSSM_EXECUTABLE,
                 withQuick({some, out2b, "--returnparameterfile", returned2}));
  EXPECT_EQ(r.exitCode, 1) << r.err;
  EXPECT_NE(r.err.find("broken: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("broken.vtk': the file is truncated"), std::string::npos) << r.err;
  const std::string results2 = slurp(returned2);
  EXPECT_NE(results2.find("subjectsSkipped = 1"), std::string::npos) << results2;
  EXPECT_NE(results2.find("skippedSubjects = broken: "), std::string::npos) << results2;
  // No model: 2 or more, and the reason.
  fs::remove(some + "/clavicle-01.nrrd");
  fs::remove(some + "/clavicle-02.nrrd");
  const std::string out3 = freshFolder("cli-none-out") + "/model";
  r = runProcess(TUBULAR_EXECUTABLE, withQuick({"ssm", "build", some, out3}));
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("at least 3 usable subjects"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("broken"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out3 + "/model.vtp"));
}

TEST(TubularSSMCli, RefusesBadFoldersAndOptionsBeforeAnyWork)
{
  const std::string in = smallPopulation("cli-refuse", false);
  // An output folder of someone else's files: refused, untouched.
  const std::string other = freshFolder("cli-other");
  writeText(other + "/keep.txt", "mine\n");
  ProcessResult r = runProcess(TUBULARSSM_EXECUTABLE, withQuick({in, other}));
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("did not write"), std::string::npos) << r.err;
  EXPECT_EQ(std::distance(fs::directory_iterator(other), fs::directory_iterator()), 1);
  // The output is the input folder.
  r = runProcess(TUBULARSSM_EXECUTABLE, withQuick({in, in}));
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("input"), std::string::npos) << r.err;
  // A missing input folder, an output whose parent is missing, a file as output folder.
  r = runProcess(TUBULARSSM_EXECUTABLE, {in + "/nowhere", freshFolder("cli-x") + "/m"});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("no such file or folder"), std::string::npos) << r.err;
  r = runProcess(TUBULARSSM_EXECUTABLE, {in, "/nonexistent-parent-folder/model"});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("does not exist"), std::string::npos) << r.err;
  r = runProcess(TUBULARSSM_EXECUTABLE, {in, in + "/subjects.csv"});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("is a file"), std::string::npos) << r.err;
  // Options out of range are refused by the command line's own check.
  r = runProcess(TUBULARSSM_EXECUTABLE, {in, freshFolder("cli-y") + "/m", "--levels", "9"});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("levels"), std::string::npos) << r.err;
  // A subject table with a bad point: named with line and column, nothing written.
  const std::string table = freshFolder("cli-table") + "/table.csv";
  writeText(table, "id,first_end\nclavicle-01,\"1 2\"\n");
  const std::string out = freshFolder("cli-z") + "/m";
  r = runProcess(TUBULARSSM_EXECUTABLE, withQuick({in, out, "--subjectTable", table}));
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("line 2, column first_end"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out + "/model.vtp"));
  // The input files are as they were.
  EXPECT_TRUE(fs::exists(in + "/clavicle-01.nrrd"));
  EXPECT_FALSE(fs::exists(in + "/cache"));
}
