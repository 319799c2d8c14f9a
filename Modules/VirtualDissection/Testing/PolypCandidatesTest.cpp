#include "IO/MarkupsIO.h"
#include "IO/MeshConversion.h"
#include "IO/MeshIO.h"
#include "Phantoms/PolypPhantoms.h"
#include "Phantoms/TubePhantoms.h"
#include "RunProcess.h"
#include "Scene/vtkTubularMarkupsNode.h"
#include "Scene/vtkTubularModelNode.h"
#include "Scene/vtkTubularParameterNode.h"
#include "vtkPolypCandidatesLogic.h"
#include "vtkVirtualDissectionLogic.h"

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkIntArray.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <regex>

using namespace tubular;

namespace
{

std::string scratch(const std::string& name)
{
  return ::testing::TempDir() + "polyps-" + std::to_string(::getpid()) + "-" + name;
}

const phantoms::DetectionColonPhantom& colon()
{
  static const phantoms::DetectionColonPhantom phantom = []
  {
    phantoms::DetectionColonSpec spec;
    spec.vertexCount = 90000;
    spec.polyps = 9;
    spec.seed = 7;
    return phantoms::detectionColonPhantom(spec);
  }();
  return phantom;
}

// The phantom polyp nearest a point, and how far its top is.
std::pair<const phantoms::SessilePolyp*, double> nearestPolyp(const Eigen::Vector3d& p)
{
  const phantoms::SessilePolyp* best = nullptr;
  double distance = 1e300;
  for (const phantoms::SessilePolyp& polyp : colon().polyps)
  {
    if ((polyp.top - p).norm() < distance)
    {
      distance = (polyp.top - p).norm();
      best = &polyp;
    }
  }
  return {best, distance};
}

} // namespace

TEST(PolypCandidatesLogic, WritesTheCandidatesInRankOrderWithTheirSizesAndTheFeatureArrays)
{
  vtkNew<vtkPolypCandidatesLogic> logic;
  vtkNew<vtkTubularModelNode> input, features;
  vtkNew<vtkTubularMarkupsNode> candidates;
  vtkNew<vtkTubularParameterNode> parameters;
  input->SetName("colon");
  input->SetAndObservePolyData(toPolyData(colon().mesh));
  logic->SetDefaultParameters(parameters);
  ASSERT_TRUE(logic->Detect(input, parameters, candidates, features)) << logic->GetErrorMessage();
  std::printf("%s", logic->GetReport());
  const int n = candidates->GetNumberOfControlPoints();
  ASSERT_GT(n, 2);
  EXPECT_EQ(n, logic->GetNumberOfCandidates());
  double previous = 2.0;
  int onPolyps = 0;
  for (int i = 0; i < n; ++i)
  {
    EXPECT_EQ(std::string(candidates->GetNthControlPointLabel(i)), std::to_string(i + 1));
    const std::string description = candidates->GetNthControlPointDescription(i);
    std::smatch m;
    ASSERT_TRUE(std::regex_search(
        description, m, std::regex("size ([0-9.]+) mm, height ([0-9.]+) mm, score ([0-9.]+)")))
        << description;
    const double size = std::stod(m[1]), score = std::stod(m[3]);
    EXPECT_GE(size, 5.0);       // the minimum size, less the measurement's 1 mm
    EXPECT_LE(score, previous); // rank order
    previous = score;
    double p[3];
    candidates->GetNthControlPointPosition(i, p);
    const auto [polyp, distance] = nearestPolyp(Eigen::Vector3d(p[0], p[1], p[2]));
    if (distance < std::max(5.0, 0.5 * polyp->size + 2.0))
    {
      ++onPolyps;
      EXPECT_NEAR(size, polyp->size, 2.0) << "candidate " << i + 1;
    }
  }
  EXPECT_GE(onPolyps, n - 1);
  vtkPolyData* model = features->GetPolyData();
  ASSERT_NE(model, nullptr);
  for (const char* name : {"ShapeIndex", "Curvedness", "PolypLikelihood"})
  {
    vtkDataArray* array = model->GetPointData()->GetArray(name);
    ASSERT_NE(array, nullptr) << name;
    EXPECT_EQ(array->GetNumberOfTuples(), model->GetNumberOfPoints());
  }
  // At a polyp's top the likelihood is high; the shape index there is a cap's.
  const phantoms::SessilePolyp& largest =
      *std::max_element(colon().polyps.begin(), colon().polyps.end(),
                        [](const auto& a, const auto& b) { return a.size < b.size; });
  const vtkIdType top = model->FindPoint(largest.top.x(), largest.top.y(), largest.top.z());
  EXPECT_GT(model->GetPointData()->GetArray("ShapeIndex")->GetTuple1(top), 0.8);
  EXPECT_GT(model->GetPointData()->GetArray("PolypLikelihood")->GetTuple1(top), 0.5);

  // Bad settings: refused by name, the outputs untouched.
  for (const auto& [name, value] : {std::pair<const char*, const char*>{"Sensitivity", "extreme"},
                                    {"MinimumSize", "-2"},
                                    {"MinimumSize", "six"},
                                    {"Segment", "3"}})
  {
    vtkNew<vtkTubularParameterNode> bad;
    logic->SetDefaultParameters(bad);
    bad->SetParameter(name, value);
    const vtkMTimeType before = candidates->GetMTime();
    EXPECT_FALSE(logic->Detect(input, bad, candidates, features)) << name << "=" << value;
    EXPECT_NE(std::string(logic->GetErrorMessage()).find("colon"), std::string::npos)
        << logic->GetErrorMessage();
    EXPECT_EQ(candidates->GetMTime(), before);
    EXPECT_EQ(candidates->GetNumberOfControlPoints(), n);
  }
}

TEST(PolypCandidatesLogic, SearchesEverySegmentOfACollapsedColon)
{
  // Two segments: the phantom twice, the second shifted 300 mm; the candidates of both, each
  // saying its segment.
  vtkSmartPointer<vtkPolyData> one = toPolyData(colon().mesh);
  TriangleMesh shifted = colon().mesh;
  shifted.V.col(0).array() += 300.0;
  TriangleMesh both = colon().mesh;
  both.V.conservativeResize(both.vertexCount() * 2, 3);
  both.V.bottomRows(shifted.vertexCount()) = shifted.V;
  both.F.conservativeResize(both.faceCount() * 2, 3);
  both.F.bottomRows(shifted.faceCount()) = shifted.F.array() + shifted.vertexCount();
  vtkSmartPointer<vtkPolyData> surface = toPolyData(both);
  vtkNew<vtkIntArray> segment;
  segment->SetName("Segment");
  for (int f = 0; f < both.faceCount(); ++f)
  {
    segment->InsertNextValue(f < colon().mesh.faceCount() ? 1 : 2);
  }
  surface->GetCellData()->AddArray(segment);
  vtkNew<vtkPolypCandidatesLogic> logic;
  vtkNew<vtkTubularModelNode> input;
  vtkNew<vtkTubularMarkupsNode> alone, candidates;
  vtkNew<vtkTubularParameterNode> parameters;
  logic->SetDefaultParameters(parameters);
  input->SetAndObservePolyData(one);
  ASSERT_TRUE(logic->Detect(input, parameters, alone));
  input->SetAndObservePolyData(surface);
  ASSERT_TRUE(logic->Detect(input, parameters, candidates)) << logic->GetErrorMessage();
  EXPECT_EQ(candidates->GetNumberOfControlPoints(), 2 * alone->GetNumberOfControlPoints());
  int second = 0;
  for (int i = 0; i < candidates->GetNumberOfControlPoints(); ++i)
  {
    double p[3];
    candidates->GetNthControlPointPosition(i, p);
    const bool shiftedOne = p[0] > 150.0;
    second += shiftedOne;
    EXPECT_NE(std::string(candidates->GetNthControlPointDescription(i))
                  .find(shiftedOne ? "(segment 2)" : "(segment 1)"),
              std::string::npos);
  }
  EXPECT_EQ(second, alone->GetNumberOfControlPoints());
}

TEST(PolypCandidatesCli, WritesAMarkupsFileInLpsAndRefusesABrokenInput)
{
  const std::string input = scratch("colon.vtp"), output = scratch("candidates.mrk.json");
  const std::string returns = scratch("returns.txt");
  writeSurface(toPolyData(colon().mesh), input);
  const auto run = test::runProcess(POLYPCANDIDATES_EXECUTABLE,
                                    {input, output, "--returnparameterfile", returns});
  ASSERT_EQ(run.exitCode, 0) << run.err;
  const std::string values = test::slurp(returns);
  std::smatch count;
  ASSERT_TRUE(std::regex_search(values, count, std::regex("candidateCount = ([0-9]+)"))) << values;
  vtkSmartPointer<vtkTubularMarkupsNode> read = readMarkups(output);
  ASSERT_EQ(read->GetNumberOfControlPoints(), std::stoi(count[1]));
  ASSERT_GT(read->GetNumberOfControlPoints(), 0);
  // The file is LPS; read back in RAS, each candidate lies on a polyp of the (RAS) phantom.
  double p[3];
  read->GetNthControlPointPosition(0, p);
  EXPECT_LT(nearestPolyp(Eigen::Vector3d(p[0], p[1], p[2])).second, 5.0);
  std::ifstream file(output);
  const std::string json((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  EXPECT_NE(json.find("\"LPS\""), std::string::npos);
  EXPECT_NE(json.find("size "), std::string::npos);

  // A truncated file: a message naming it, exit 1, no output.
  const std::string broken = scratch("broken.vtp"), none = scratch("none.mrk.json");
  {
    std::ifstream in(input, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream out(broken, std::ios::binary);
    out << bytes.substr(0, bytes.size() / 3);
  }
  const auto refused = test::runProcess(POLYPCANDIDATES_EXECUTABLE, {broken, none});
  EXPECT_EQ(refused.exitCode, 1) << refused.err;
  EXPECT_NE(refused.err.find("broken.vtp"), std::string::npos) << refused.err;
  EXPECT_FALSE(test::fileExists(none));
  const auto badOption =
      test::runProcess(POLYPCANDIDATES_EXECUTABLE, {input, none, "--sensitivity", "extreme"});
  EXPECT_EQ(badOption.exitCode, 2) << badOption.err;
  EXPECT_FALSE(test::fileExists(none));
  for (const auto& path : {input, output, returns, broken})
  {
    std::remove(path.c_str());
  }
}
