// The ColonRegistration logic and CLI on the supine-prone phantom files (tubular phantom
// supine-prone): the polyps found again where the prone holds them, the correspondence on the
// flat model one to one, uncertain points said, bad input refused with nothing written.
#include "IO/MarkupsIO.h"
#include "IO/MeshIO.h"
#include "IO/PhantomFiles.h"
#include "RunProcess.h"
#include "Scene/vtkTubularMarkupsNode.h"
#include "Scene/vtkTubularModelNode.h"
#include "Scene/vtkTubularParameterNode.h"
#include "vtkColonRegistrationLogic.h"

#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkIdList.h>
#include <vtkImageData.h>
#include <vtkPNGReader.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>

using namespace tubular;

namespace
{

constexpr double kTwoPi = 6.283185307179586;

// The phantom pair, written once (30,000 and 22,500 vertices).
const std::string& phantomFolder()
{
  static const std::string folder = []
  {
    const std::string f =
        ::testing::TempDir() + "registration-" + std::to_string(::getpid()) + "-phantom";
    writeSupineProneScans(f, 30000);
    return f;
  }();
  return folder;
}

std::string file(const std::string& name)
{
  return (std::filesystem::path(phantomFolder()) / name).string();
}

vtkSmartPointer<vtkTubularModelNode> model(const std::string& path)
{
  auto node = vtkSmartPointer<vtkTubularModelNode>::New();
  node->SetName(path.c_str());
  node->SetAndObservePolyData(readSurface(path));
  return node;
}

double distance(vtkTubularMarkupsNode* a, int i, vtkTubularMarkupsNode* b, int j)
{
  double p[3], q[3];
  a->GetNthControlPointPosition(i, p);
  b->GetNthControlPointPosition(j, q);
  return std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                   (p[2] - q[2]) * (p[2] - q[2]));
}

} // namespace

TEST(ColonRegistrationLogic, FindsThePolypsAgainOneToOneAndSaysWhatItCannotKnow)
{
  vtkSmartPointer<vtkTubularModelNode> supine = model(file("supine.vtk"));
  vtkSmartPointer<vtkTubularModelNode> prone = model(file("prone.vtk"));
  vtkSmartPointer<vtkTubularMarkupsNode> polyps = readMarkups(file("supine-polyps.mrk.json"));
  vtkSmartPointer<vtkTubularMarkupsNode> truth = readMarkups(file("prone-polyps.mrk.json"));
  const int known = polyps->GetNumberOfControlPoints();
  ASSERT_GE(known, 6);
  // One more point: a vertex of the supine's first ring, at the material's first end, which the
  // prone (cut at 2 % of the colon) does not hold.
  const double* first = supine->GetPolyData()->GetPoint(0);
  polyps->AddControlPoint(first[0], first[1], first[2], "first end");
  vtkNew<vtkColonRegistrationLogic> logic;
  vtkNew<vtkTubularParameterNode> parameters;
  logic->SetDefaultParameters(parameters);
  vtkNew<vtkTubularMarkupsNode> found;
  vtkNew<vtkTubularModelNode> supineFlat, proneFlat;
  ASSERT_TRUE(
      logic->RegisterColons(supine, prone, parameters, polyps, found, supineFlat, proneFlat))
      << logic->GetErrorMessage();
  std::printf("%s", logic->GetReport());
  ASSERT_EQ(found->GetNumberOfControlPoints(), known + 1);
  std::vector<double> errors;
  for (int k = 0; k < known; ++k)
  {
    EXPECT_STREQ(found->GetNthControlPointLabel(k), truth->GetNthControlPointLabel(k));
    EXPECT_STREQ(found->GetNthControlPointDescription(k), polyps->GetNthControlPointDescription(k));
    errors.push_back(distance(found, k, truth, k));
  }
  std::sort(errors.begin(), errors.end());
  std::printf("polyps: median %.2f mm, worst %.2f mm\n", errors[errors.size() / 2], errors.back());
  EXPECT_LE(errors[errors.size() / 2], 6.0);
  EXPECT_LE(errors.back(), 15.0);
  EXPECT_STREQ(found->GetNthControlPointLabel(known), "first end");
  EXPECT_NE(std::string(found->GetNthControlPointDescription(known)).find("uncertain"),
            std::string::npos);
  EXPECT_EQ(logic->GetNumberOfUncertainPoints(), 1);
  EXPECT_FALSE(logic->GetPoorMatch());
  EXPECT_GT(logic->GetMinimumJacobian(), 0.0);

  // The correspondence on the supine's flat model: every face keeps its orientation when its
  // corners are moved to their prone flat coordinates (the angle unwrapped about the first), all
  // kept or all reversed (a map that mirrors the angle reverses every face). A sliver of the flat
  // mesh (a fold's steep wall that the parameterization crushed: its height under a twentieth of
  // its longest edge) cannot witness it: the straight edges between its mapped corners are not
  // the map's image of its edges, and any smooth map that is not affine may turn it over by a
  // hair. Those are counted apart (the map itself: its Jacobian, checked above, is positive).
  vtkPolyData* flat = supineFlat->GetPolyData();
  vtkDataArray* to = flat->GetPointData()->GetArray("TargetFlatCoordinates");
  vtkDataArray* inside = flat->GetPointData()->GetArray("RegistrationInside");
  ASSERT_NE(to, nullptr);
  ASSERT_NE(inside, nullptr);
  ASSERT_NE(flat->GetPointData()->GetArray("TargetSurfacePosition"), nullptr);
  ASSERT_NE(proneFlat->GetPolyData(), nullptr);
  int faces = 0, kept = 0, turned = 0, slivers = 0, sliversTurned = 0;
  vtkNew<vtkIdList> corners;
  for (vtkIdType c = 0; c < flat->GetNumberOfCells(); ++c)
  {
    flat->GetCellPoints(c, corners);
    if (corners->GetNumberOfIds() != 3)
    {
      continue;
    }
    double plane[3][2], mapped[3][2];
    bool both = true;
    for (int k = 0; k < 3; ++k)
    {
      const vtkIdType v = corners->GetId(k);
      const double* p = flat->GetPoint(v);
      plane[k][0] = p[0];
      plane[k][1] = p[1];
      mapped[k][0] = to->GetComponent(v, 0);
      mapped[k][1] = to->GetComponent(v, 1);
      both = both && inside->GetComponent(v, 0) > 0.5;
      if (k > 0)
      {
        mapped[k][0] = mapped[0][0] + std::remainder(mapped[k][0] - mapped[0][0], kTwoPi);
      }
    }
    const auto area = [](const double x[3][2]) {
      return (x[1][0] - x[0][0]) * (x[2][1] - x[0][1]) - (x[2][0] - x[0][0]) * (x[1][1] - x[0][1]);
    };
    const double a = area(plane), b = area(mapped);
    if (!both || a == 0.0)
    {
      continue;
    }
    double longest = 0.0;
    for (int k = 0; k < 3; ++k)
    {
      const double dx = plane[(k + 1) % 3][0] - plane[k][0],
                   dy = plane[(k + 1) % 3][1] - plane[k][1];
      longest = std::max(longest, dx * dx + dy * dy);
    }
    const bool same = (a > 0.0) == (b > 0.0);
    if (std::abs(a) / longest < 0.05)
    {
      ++slivers;
      sliversTurned += same ? 0 : 1;
      continue;
    }
    ++faces;
    same ? ++kept : ++turned;
  }
  std::printf("flat faces inside both: %d, orientation kept %d, turned over %d; slivers %d, of "
              "them turned over %d\n",
              faces, kept, turned, slivers, sliversTurned);
  ASSERT_GT(faces, 20000);
  EXPECT_EQ(std::min(kept, turned), 0);
  EXPECT_LE(sliversTurned, slivers / 20);

  // Without a registration there is no picture; with one, a picture is written.
  vtkNew<vtkColonRegistrationLogic> fresh;
  EXPECT_FALSE(fresh->WriteImage(file("none.png").c_str()));
  EXPECT_FALSE(std::filesystem::exists(file("none.png")));
  ASSERT_TRUE(logic->WriteImage(file("registration.png").c_str())) << logic->GetErrorMessage();
  vtkNew<vtkPNGReader> png;
  png->SetFileName(file("registration.png").c_str());
  png->Update();
  int dimensions[3];
  png->GetOutput()->GetDimensions(dimensions);
  EXPECT_GT(dimensions[0], 300);
  EXPECT_GT(dimensions[1], 500); // 1 px per mm of a colon over 500 mm long
}

TEST(ColonRegistrationCli, WritesTheTargetPointsAndReturnsTheOffsetsAndRefusesBrokenInput)
{
  const std::string out = file("found.mrk.json"), returns = file("returns.txt");
  const std::string image = file("pair.png"), flat = file("supine-flat.vtp");
  const auto run =
      test::runProcess(COLONREGISTRATION_EXECUTABLE,
                       {file("prone.vtk"), file("supine.vtk"), file("prone-polyps.mrk.json"), out,
                        "--registrationImage", image, "--sourceFlatModel", flat, "--levels", "2",
                        "--returnparameterfile", returns});
  ASSERT_EQ(run.exitCode, 0) << run.err;
  const std::string values = test::slurp(returns);
  for (const char* name : {"axialOffset", "angularOffset", "meanResidual", "poorMatch",
                           "uncertainPoints", "twistRange", "correlation", "reversed"})
  {
    EXPECT_TRUE(std::regex_search(values, std::regex(std::string(name) + " = "))) << name << "\n"
                                                                                  << values;
  }
  EXPECT_TRUE(std::regex_search(values, std::regex("poorMatch = false"))) << values;
  // Prone to supine: the polyps land on the supine's (the file in LPS, read back in RAS).
  vtkSmartPointer<vtkTubularMarkupsNode> found = readMarkups(out);
  vtkSmartPointer<vtkTubularMarkupsNode> truth = readMarkups(file("supine-polyps.mrk.json"));
  ASSERT_EQ(found->GetNumberOfControlPoints(), truth->GetNumberOfControlPoints());
  std::vector<double> errors;
  for (int k = 0; k < found->GetNumberOfControlPoints(); ++k)
  {
    EXPECT_STREQ(found->GetNthControlPointLabel(k), truth->GetNthControlPointLabel(k));
    errors.push_back(distance(found, k, truth, k));
  }
  std::sort(errors.begin(), errors.end());
  EXPECT_LE(errors[errors.size() / 2], 6.0);
  EXPECT_TRUE(test::fileExists(image));
  EXPECT_NE(readSurface(flat)->GetPointData()->GetArray("TargetFlatCoordinates"), nullptr);

  // A truncated points file: a message naming it, exit 1, nothing written, the input untouched.
  const std::string broken = file("broken.mrk.json"), none = file("none.mrk.json");
  {
    const std::string bytes = test::slurp(file("prone-polyps.mrk.json"));
    std::ofstream(broken) << bytes.substr(0, bytes.size() / 2);
  }
  const std::string before = test::slurp(broken);
  const auto refused =
      test::runProcess(COLONREGISTRATION_EXECUTABLE, {file("prone.vtk"), file("supine.vtk"), broken,
                                                      none, "--registrationImage", file("no.png")});
  EXPECT_EQ(refused.exitCode, 1) << refused.err;
  EXPECT_NE(refused.err.find("broken.mrk.json"), std::string::npos) << refused.err;
  EXPECT_FALSE(test::fileExists(none));
  EXPECT_FALSE(test::fileExists(file("no.png")));
  EXPECT_EQ(test::slurp(broken), before);
  // A surface that is no tube (a closed box of faces would do; the points file is not one).
  const auto notATube = test::runProcess(
      COLONREGISTRATION_EXECUTABLE,
      {file("prone.vtk"), file("supine-polyps.mrk.json"), file("prone-polyps.mrk.json"), none});
  EXPECT_EQ(notATube.exitCode, 1) << notATube.err;
  EXPECT_NE(notATube.err.find("supine-polyps.mrk.json"), std::string::npos) << notATube.err;
  EXPECT_FALSE(test::fileExists(none));
  const auto badLevels = test::runProcess(COLONREGISTRATION_EXECUTABLE,
                                          {file("prone.vtk"), file("supine.vtk"),
                                           file("prone-polyps.mrk.json"), none, "--levels", "9"});
  EXPECT_NE(badLevels.exitCode, 0) << badLevels.err;
  EXPECT_FALSE(test::fileExists(none));
}

// The prone collapsed over two stretches (three segments, cell array Segment): the supine's
// polyps are found where the prone holds them, those in a collapsed stretch are said to be
// uncertain; flat models are refused for a scan in segments, before any work.
TEST(ColonRegistrationLogic, AProneCollapsedInPlacesIsRegisteredSegmentBySegment)
{
  const std::string folder =
      ::testing::TempDir() + "registration-" + std::to_string(::getpid()) + "-collapsed";
  writeSupineProneScans(folder, 30000, 0, true);
  vtkSmartPointer<vtkTubularModelNode> supine = model(folder + "/supine.vtk");
  vtkSmartPointer<vtkTubularModelNode> prone = model(folder + "/prone.vtk");
  vtkSmartPointer<vtkTubularMarkupsNode> polyps = readMarkups(folder + "/supine-polyps.mrk.json");
  vtkSmartPointer<vtkTubularMarkupsNode> truth = readMarkups(folder + "/prone-polyps.mrk.json");
  vtkNew<vtkColonRegistrationLogic> logic;
  vtkNew<vtkTubularParameterNode> parameters;
  logic->SetDefaultParameters(parameters);
  vtkNew<vtkTubularMarkupsNode> found;
  vtkNew<vtkTubularModelNode> flat;
  EXPECT_FALSE(logic->RegisterColons(supine, prone, parameters, polyps, found, flat));
  EXPECT_NE(std::string(logic->GetErrorMessage()).find("one segment"), std::string::npos)
      << logic->GetErrorMessage();
  EXPECT_EQ(found->GetNumberOfControlPoints(), 0);
  EXPECT_EQ(flat->GetPolyData(), nullptr);
  ASSERT_TRUE(logic->RegisterColons(supine, prone, parameters, polyps, found))
      << logic->GetErrorMessage();
  std::printf("%s", logic->GetReport());
  EXPECT_NE(std::string(logic->GetReport()).find("3 segments"), std::string::npos);
  ASSERT_EQ(found->GetNumberOfControlPoints(), polyps->GetNumberOfControlPoints());
  int collapsed = 0, said = 0;
  std::vector<double> errors;
  for (int k = 0; k < found->GetNumberOfControlPoints(); ++k)
  {
    const std::string label = found->GetNthControlPointLabel(k);
    const bool uncertain =
        std::string(found->GetNthControlPointDescription(k)).find("collapsed") != std::string::npos;
    int t = -1;
    for (int j = 0; j < truth->GetNumberOfControlPoints(); ++j)
    {
      t = label == truth->GetNthControlPointLabel(j) ? j : t;
    }
    if (t < 0)
    {
      ++collapsed; // the prone does not hold it
      said += uncertain ? 1 : 0;
      continue;
    }
    // A polyp the prone holds next to a collapsed stretch may be called uncertain (the gap's
    // end is known to a few millimetres); one that is not must be where the prone's is.
    if (!uncertain)
    {
      errors.push_back(distance(found, k, truth, t));
    }
  }
  std::sort(errors.begin(), errors.end());
  ASSERT_GE(errors.size(), 4u);
  std::printf("collapsed prone: %zu polyps held, median %.2f mm, worst %.2f mm; %d in collapsed "
              "stretches, %d said so\n",
              errors.size(), errors[errors.size() / 2], errors.back(), collapsed, said);
  EXPECT_LE(errors[errors.size() / 2], 6.0);
  EXPECT_LE(errors.back(), 15.0);
  EXPECT_EQ(collapsed, 2);
  EXPECT_EQ(said, collapsed);
  EXPECT_LE(logic->GetNumberOfUncertainPoints(), collapsed + 1);
  std::filesystem::remove_all(folder);
}
