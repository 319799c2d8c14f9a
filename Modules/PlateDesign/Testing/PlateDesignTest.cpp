// PlateDesign end to end through its logic and its command, on model folders written here with
// known populations: three sizes of one bent elliptic tube.

#include "Core/Random.h"
#include "IO/MarkupsIO.h"
#include "IO/MeshConversion.h"
#include "IO/MeshIO.h"
#include "IO/OutputFolder.h"
#include "IO/ReportText.h"
#include "IO/ShapeModelFolder.h"
#include "Mesh/MeshTopology.h"
#include "PlateDesignRun.h"
#include "Plates/PlateClustering.h"
#include "Rendering/DisplayCheck.h"
#include "RunProcess.h"
#include "Scene/ArrayNames.h"
#include "Scene/vtkTubularMarkupsNode.h"
#include "Scene/vtkTubularParameterNode.h"
#include "Scene/vtkTubularPlateSetNode.h"
#include "vtkPlateDesignLogic.h"

#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkImplicitPolyDataDistance.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

using namespace tubular;
namespace fs = std::filesystem;

namespace
{

constexpr int kAround = 32, kAlong = 40;
constexpr double kLength = 8.0; // h

std::string freshFolder(const std::string& name)
{
  const fs::path path =
      fs::temp_directory_path() / ("platedesign-" + std::to_string(::getpid()) + "-" + name);
  fs::remove_all(path);
  fs::create_directories(path);
  return path.string();
}

std::string fileText(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

int landmark(int i, int j)
{
  return j * kAround + ((i % kAround) + kAround) % kAround;
}

Faces gridFaces()
{
  Faces F(2 * kAround * (kAlong - 1), 3);
  int f = 0;
  for (int j = 0; j + 1 < kAlong; ++j)
  {
    for (int i = 0; i < kAround; ++i)
    {
      const int a = landmark(i, j), b = landmark(i + 1, j), c = landmark(i, j + 1),
                d = landmark(i + 1, j + 1);
      F.row(f++) << a, b, d;
      F.row(f++) << a, d, c;
    }
  }
  return F;
}

// A bent tube with an elliptic section, 120 mm long, scaled by `scale`, in the model frame.
Eigen::Matrix<double, Eigen::Dynamic, 3> subjectLandmarks(double scale, double bend)
{
  Eigen::Matrix<double, Eigen::Dynamic, 3> p(kAround * kAlong, 3);
  for (int j = 0; j < kAlong; ++j)
  {
    for (int i = 0; i < kAround; ++i)
    {
      const double theta = 2.0 * M_PI * i / kAround, t = static_cast<double>(j) / (kAlong - 1);
      const double z = 120.0 * t;
      p.row(landmark(i, j)) << scale * (7.0 * std::cos(theta) + bend * (z - 60.0) * (z - 60.0)),
          scale * 4.5 * std::sin(theta), scale * z;
    }
  }
  return p;
}

vtkSmartPointer<vtkPolyData> gridPoly(const Eigen::Matrix<double, Eigen::Dynamic, 3>& points)
{
  TriangleMesh mesh;
  mesh.V = points;
  mesh.F = gridFaces();
  vtkSmartPointer<vtkPolyData> poly = toPolyData(mesh);
  vtkNew<vtkDoubleArray> uv;
  uv->SetName(arrays::CylindricalCoordinates);
  uv->SetNumberOfComponents(2);
  uv->SetNumberOfTuples(kAround * kAlong);
  for (int j = 0; j < kAlong; ++j)
  {
    for (int i = 0; i < kAround; ++i)
    {
      uv->SetTuple2(landmark(i, j), 2.0 * M_PI * i / kAround, kLength * j / (kAlong - 1));
    }
  }
  poly->GetPointData()->AddArray(uv);
  vtkNew<vtkDoubleArray> h;
  h->SetName(arrays::CylinderLength);
  h->InsertNextValue(kLength);
  poly->GetFieldData()->AddArray(h);
  return poly;
}

void addStrings(vtkPolyData* poly, const char* name, const std::vector<std::string>& values)
{
  poly->GetFieldData()->AddArray(stringArray(name, values));
}

struct Population
{
  std::string folder;
  std::vector<std::string> ids;
  std::vector<int> sizeGroup;
};

// 3 sizes x `perSize` subjects (1 % spread, 0.05 mm noise), each stored moved rigidly with its
// SubjectToModel matrix, as TubularSSM writes them.
Population writeModelFolder(const std::string& name, int perSize = 6)
{
  Population population;
  population.folder = freshFolder(name);
  const fs::path folder(population.folder);
  fs::create_directories(folder / "corresponded");
  Random random(17);
  std::vector<Eigen::Matrix<double, Eigen::Dynamic, 3>> subjects;
  for (int group = 0; group < 3; ++group)
  {
    for (int s = 0; s < perSize; ++s)
    {
      const double scale = (0.9 + 0.1 * group) * (1.0 + 0.01 * random.uniform(-1, 1));
      Eigen::Matrix<double, Eigen::Dynamic, 3> p =
          subjectLandmarks(scale, 0.001 * random.uniform(0.8, 1.2));
      p += Eigen::Matrix<double, Eigen::Dynamic, 3>::NullaryExpr(
          p.rows(), 3, [&] { return 0.05 * random.uniform(-1, 1); });
      const std::string id = "bone-" + std::to_string(group) + std::to_string(s);
      population.ids.push_back(id);
      population.sizeGroup.push_back(group);
      subjects.push_back(p);
      // Stored in "input" coordinates: moved by M; SubjectToModel = M^-1 (LPS in the file).
      const Eigen::Matrix3d R = Eigen::Quaterniond(random.uniform(-1, 1), random.uniform(-1, 1),
                                                   random.uniform(-1, 1), random.uniform(-1, 1))
                                    .normalized()
                                    .toRotationMatrix();
      const Eigen::Vector3d t(random.uniform(-40, 40), random.uniform(-40, 40), 0.0);
      const Eigen::Matrix<double, Eigen::Dynamic, 3> input =
          (p * R.transpose()).rowwise() + t.transpose();
      Eigen::Matrix4d toModel = Eigen::Matrix4d::Identity();
      toModel.topLeftCorner<3, 3>() = R.transpose();
      toModel.topRightCorner<3, 1>() = -R.transpose() * t;
      const Eigen::Matrix4d flip = Eigen::Vector4d(-1, -1, 1, 1).asDiagonal();
      const Eigen::Matrix4d lps = flip * toModel * flip;
      vtkSmartPointer<vtkPolyData> poly = gridPoly(input);
      vtkNew<vtkDoubleArray> m;
      m->SetName(arrays::SubjectToModel);
      m->SetNumberOfComponents(16);
      m->SetNumberOfTuples(1);
      for (int r = 0; r < 4; ++r)
      {
        for (int c = 0; c < 4; ++c)
        {
          m->SetComponent(0, 4 * r + c, lps(r, c));
        }
      }
      poly->GetFieldData()->AddArray(m);
      writeSurface(poly, (folder / "corresponded" / (id + ".vtp")).string());
    }
  }
  Eigen::Matrix<double, Eigen::Dynamic, 3> mean =
      Eigen::Matrix<double, Eigen::Dynamic, 3>::Zero(kAround * kAlong, 3);
  for (const auto& p : subjects)
  {
    mean += p / static_cast<double>(subjects.size());
  }
  vtkSmartPointer<vtkPolyData> model = gridPoly(mean);
  const int ns = static_cast<int>(subjects.size());
  vtkNew<vtkDoubleArray> coefficients, variances;
  coefficients->SetName(arrays::SubjectCoefficients);
  coefficients->SetNumberOfComponents(3);
  coefficients->SetNumberOfTuples(ns);
  for (int i = 0; i < ns; ++i)
  {
    coefficients->SetTuple3(i, population.sizeGroup[i] - 1.0, random.uniform(-1, 1),
                            random.uniform(-1, 1));
  }
  variances->SetName(arrays::Variances);
  for (double v : {100.0, 10.0, 1.0})
  {
    variances->InsertNextValue(v);
  }
  model->GetFieldData()->AddArray(coefficients);
  model->GetFieldData()->AddArray(variances);
  // Mode j: every landmark moved along axis j, sqrt(variance j) times a unit vector.
  for (int j = 0; j < 3; ++j)
  {
    vtkNew<vtkDoubleArray> mode;
    mode->SetName(("Mode" + std::to_string(j + 1)).c_str());
    mode->SetNumberOfComponents(3);
    mode->SetNumberOfTuples(model->GetNumberOfPoints());
    mode->Fill(0.0);
    const double size =
        std::sqrt(variances->GetValue(j) / static_cast<double>(model->GetNumberOfPoints()));
    for (vtkIdType k = 0; k < model->GetNumberOfPoints(); ++k)
    {
      mode->SetComponent(k, j, size);
    }
    model->GetPointData()->AddArray(mode);
  }
  addStrings(model, arrays::SubjectIds, population.ids);
  addStrings(model, arrays::Groups, std::vector<std::string>(ns, ""));
  addStrings(model, arrays::Sides, std::vector<std::string>(ns, "R"));
  addStrings(model, arrays::Pairs, std::vector<std::string>(ns, ""));
  // A mask: columns 4 .. 11 around, rows 10 .. 29 along.
  vtkNew<vtkDoubleArray> mask;
  mask->SetName("Anterior");
  mask->SetNumberOfTuples(kAround * kAlong);
  mask->FillValue(0.0);
  for (int j = 10; j <= 29; ++j)
  {
    for (int i = 4; i <= 11; ++i)
    {
      mask->SetValue(landmark(i, j), 1.0);
    }
  }
  model->GetPointData()->AddArray(mask);
  writeSurface(model, (folder / "model.vtp").string());
  writeFolderManifest(population.folder, ".tubularssm",
                      describeFolder(population.folder, ".tubularssm", "TubularSSM"));
  return population;
}

// The box of the mask above, in the parameter domain (half a step outside the landmarks).
std::string maskBox()
{
  const double da = 2.0 * M_PI / kAround, dt = 1.0 / (kAlong - 1);
  std::ostringstream box;
  box.precision(17);
  box << (4 - 0.5) * da << "," << (11 + 0.5) * da << "," << (10 - 0.5) * dt << ","
      << (29 + 0.5) * dt;
  return box.str();
}

vtkSmartPointer<vtkTubularParameterNode>
settings(std::initializer_list<std::pair<const char*, std::string>> values)
{
  auto p = vtkSmartPointer<vtkTubularParameterNode>::New();
  vtkNew<vtkPlateDesignLogic> logic;
  logic->SetDefaultParameters(p);
  p->SetParameter(vtkPlateDesignLogic::PicturesParameter, "false");
  p->SetParameter(vtkPlateDesignLogic::PlatesParameter, "3");
  p->SetParameter(vtkPlateDesignLogic::MaxPlatesParameter, "8");
  for (const auto& [name, value] : values)
  {
    p->SetParameter(name, value.c_str());
  }
  return p;
}

std::vector<int> clustersOf(const std::string& path)
{
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<int> clusters;
  while (std::getline(in, line))
  {
    clusters.push_back(std::stoi(line.substr(line.find(',') + 1)));
  }
  return clusters;
}

} // namespace

TEST(PlateDesign, ThreeSizesGiveThreePlatesAndEveryFile)
{
  const Population population = writeModelFolder("sizes-model");
  const std::string out = freshFolder("sizes-out") + "/plates";
  vtkNew<vtkPlateDesignLogic> logic;
  vtkNew<vtkTubularPlateSetNode> plates;
  ASSERT_TRUE(logic->DesignPlates(population.folder.c_str(),
                                  settings({{vtkPlateDesignLogic::RegionBoxParameter, maskBox()}}),
                                  out.c_str(), plates))
      << logic->GetErrorMessage();
  std::cout << logic->GetReport();
  EXPECT_EQ(logic->GetNumberOfSubjects(), 18);
  EXPECT_EQ(logic->GetNumberOfRegionLandmarks(), 8 * 20);
  const std::vector<int> clusters = clustersOf(out + "/clusters.csv");
  ASSERT_EQ(clusters.size(), 18u);
  EXPECT_NEAR(plates::adjustedRandIndex(clusters, population.sizeGroup), 1.0, 1e-12);
  const std::string fit = fileText(out + "/fit.csv");
  EXPECT_EQ(fit.substr(0, fit.find('\n')),
            "plates,objective_mm2,E50,E90,E100,LOO_E50,LOO_E90,LOO_E100");
  EXPECT_EQ(std::count(fit.begin(), fit.end(), '\n'), 1 + 8);
  // Out of sample: with three plates each subject still finds its size group in the other 17,
  // but that plate is the mean of five others, not of six with itself: the leave-one-out error
  // is larger than the in-sample one, and both are small.
  {
    std::istringstream rows(fit);
    std::string row;
    std::getline(rows, row);
    std::vector<std::vector<double>> table;
    while (std::getline(rows, row))
    {
      std::vector<double> cells;
      std::istringstream in(row);
      for (std::string cell; std::getline(in, cell, ',');)
      {
        cells.push_back(std::stod(cell));
      }
      table.push_back(cells);
    }
    ASSERT_EQ(table.size(), 8u);
    ASSERT_EQ(table[2].size(), 8u);
    EXPECT_GT(table[2][6], table[2][3]) << "LOO E90 against in-sample E90, 3 plates";
    EXPECT_LT(table[2][6], 1.0);
    EXPECT_GT(table[0][6], 2.0 * table[2][6]) << "one plate for three sizes fits worse";
  }
  EXPECT_NE(fileText(out + "/index.html").find("Right-side plates"), std::string::npos);
  // Where the region's box lies on the bone: the tubes run up z from z = 0, angle 0 along +x
  // (the subject's right in RAS) and a quarter turn along +y (anterior).
  EXPECT_NE(std::string(logic->GetReport())
                .find("Parameter domain of the region: angle 0 faces right, pi/2 anterior; "
                      "axial 0: the inferior end, axial 1: the superior end"),
            std::string::npos)
      << logic->GetReport();
  EXPECT_NE(std::string(logic->GetReport()).find("Plates are for right bones"), std::string::npos);
  EXPECT_EQ(fileText(out + "/clusters.csv").substr(0, 11), "id,cluster\n");
  EXPECT_LT(logic->GetE90(), 0.5);
  for (int k = 1; k <= 3; ++k)
  {
    const TriangleMesh solid =
        toTriangleMesh(readSurface(out + "/solid-" + std::to_string(k) + ".stl"));
    const TopologyReport t = analyzeTopology(solid);
    EXPECT_TRUE(t.isClosed() && t.isCleanManifold()) << t.toString();
    EXPECT_EQ(t.genus, 0);
    EXPECT_TRUE(fs::exists(out + "/plate-" + std::to_string(k) + ".vtp"));
  }
  EXPECT_FALSE(fs::exists(out + "/solid-4.stl"));
  ASSERT_NE(plates->GetPolyData(), nullptr);
  EXPECT_EQ(plates->GetPolyData()->GetCellData()->GetArray("PlateId")->GetRange()[1], 3.0);
  const std::string subjectFit = fileText(out + "/subject-fit.csv");
  EXPECT_EQ(subjectFit.substr(0, subjectFit.find('\n')),
            "id,cluster,E50,E90,E100,within_1mm,within_2mm");
  EXPECT_TRUE(fs::exists(out + "/index.html"));
  // The folder was written by PlateDesign: a second run replaces it.
  ASSERT_TRUE(logic->DesignPlates(population.folder.c_str(),
                                  settings({{vtkPlateDesignLogic::RegionBoxParameter, maskBox()},
                                            {vtkPlateDesignLogic::PlatesParameter, "2"}}),
                                  out.c_str()))
      << logic->GetErrorMessage();
  EXPECT_FALSE(fs::exists(out + "/solid-3.stl"));
}

TEST(PlateDesign, BoxCurveAndMaskOfTheSameLandmarksGiveTheSamePlates)
{
  const Population population = writeModelFolder("regions-model", 4);
  vtkNew<vtkPlateDesignLogic> logic;
  const std::string base = freshFolder("regions-out");
  ASSERT_TRUE(logic->DesignPlates(population.folder.c_str(),
                                  settings({{vtkPlateDesignLogic::RegionBoxParameter, maskBox()}}),
                                  (base + "/box").c_str()))
      << logic->GetErrorMessage();
  ASSERT_TRUE(logic->DesignPlates(
      population.folder.c_str(), settings({{vtkPlateDesignLogic::RegionMaskParameter, "Anterior"}}),
      (base + "/mask").c_str()))
      << logic->GetErrorMessage();
  // A closed curve on the mean through the centres of the cells around the region.
  const TriangleMesh mean = toTriangleMesh(readSurface(population.folder + "/model.vtp"));
  vtkNew<vtkTubularMarkupsNode> curve;
  curve->SetMarkupType("ClosedCurve");
  const auto cellCentre = [&](int i, int j)
  {
    // The midpoint of a cell's diagonal (a grid edge) lies on the mean at the cell's centre.
    return Eigen::Vector3d(0.5 * (mean.V.row(landmark(i, j)) + mean.V.row(landmark(i + 1, j + 1))));
  };
  for (const auto& [i, j] : std::vector<std::pair<int, int>>{{3, 9}, {11, 9}, {11, 29}, {3, 29}})
  {
    const Eigen::Vector3d p = cellCentre(i, j);
    curve->AddControlPoint(p(0), p(1), p(2));
  }
  const std::string curvePath = base + "/region.mrk.json";
  writeMarkups(curve, curvePath);
  ASSERT_TRUE(logic->DesignPlates(
      population.folder.c_str(), settings({{vtkPlateDesignLogic::RegionCurveParameter, curvePath}}),
      (base + "/curve").c_str()))
      << logic->GetErrorMessage();
  EXPECT_EQ(logic->GetNumberOfRegionLandmarks(), 160);
  for (const char* file : {"/clusters.csv", "/fit.csv", "/plate-1.vtp", "/solid-2.stl"})
  {
    EXPECT_EQ(fileText(base + "/box" + file), fileText(base + "/mask" + file)) << file;
    EXPECT_EQ(fileText(base + "/box" + file), fileText(base + "/curve" + file)) << file;
  }
}

TEST(PlateDesign, ABoxAcrossTheSeamWraps)
{
  const Population population = writeModelFolder("seam-model", 3);
  vtkNew<vtkPlateDesignLogic> logic;
  const double da = 2.0 * M_PI / kAround;
  std::ostringstream box;
  box.precision(17);
  box << (kAround - 2.5) * da << "," << 2.5 * da << ",0.25,0.75"; // columns 30, 31, 0, 1, 2
  const std::string base = freshFolder("seam-out");
  ASSERT_TRUE(logic->DesignPlates(population.folder.c_str(),
                                  settings({{vtkPlateDesignLogic::RegionBoxParameter, box.str()},
                                            {vtkPlateDesignLogic::PlatesParameter, "2"}}),
                                  (base + "/box").c_str()))
      << logic->GetErrorMessage();
  int rows = 0, first = kAlong, last = -1;
  for (int j = 0; j < kAlong; ++j)
  {
    const double t = static_cast<double>(j) / (kAlong - 1);
    if (t >= 0.25 && t <= 0.75)
    {
      ++rows;
      first = std::min(first, j);
      last = std::max(last, j);
    }
  }
  EXPECT_EQ(logic->GetNumberOfRegionLandmarks(), 5 * rows);
  // The same region drawn as a closed curve on the mean that crosses the seam: through the
  // centres of the cells around it (columns 29-30 and 2-3, rows first - 1 and last).
  const TriangleMesh mean = toTriangleMesh(readSurface(population.folder + "/model.vtp"));
  vtkNew<vtkTubularMarkupsNode> curve;
  curve->SetMarkupType("ClosedCurve");
  for (const auto& [i, j] :
       std::vector<std::pair<int, int>>{{29, first - 1}, {2, first - 1}, {2, last}, {29, last}})
  {
    const Eigen::Vector3d p =
        0.5 * (mean.V.row(landmark(i, j)) + mean.V.row(landmark(i + 1, j + 1))).transpose();
    curve->AddControlPoint(p(0), p(1), p(2));
  }
  const std::string curvePath = base + "/region.mrk.json";
  writeMarkups(curve, curvePath);
  ASSERT_TRUE(logic->DesignPlates(population.folder.c_str(),
                                  settings({{vtkPlateDesignLogic::RegionCurveParameter, curvePath},
                                            {vtkPlateDesignLogic::PlatesParameter, "2"}}),
                                  (base + "/curve").c_str()))
      << logic->GetErrorMessage();
  EXPECT_EQ(logic->GetNumberOfRegionLandmarks(), 5 * rows);
  for (const char* file : {"/clusters.csv", "/fit.csv", "/plate-1.vtp"})
  {
    EXPECT_EQ(fileText(base + "/box" + file), fileText(base + "/curve" + file)) << file;
  }
}

TEST(PlateDesign, BadInputIsRefusedByNameAndNothingIsWritten)
{
  const Population population = writeModelFolder("bad-model", 2); // 6 subjects
  vtkNew<vtkPlateDesignLogic> logic;
  const std::string base = freshFolder("bad-out");
  const auto refused = [&](const std::string& model, vtkSmartPointer<vtkTubularParameterNode> p,
                           const std::string& phrase)
  {
    const std::string out = base + "/plates";
    EXPECT_FALSE(logic->DesignPlates(model.c_str(), p, out.c_str())) << phrase;
    EXPECT_NE(std::string(logic->GetErrorMessage()).find(phrase), std::string::npos)
        << logic->GetErrorMessage();
    EXPECT_FALSE(fs::exists(out)) << phrase;
    EXPECT_TRUE(fs::is_empty(base)) << phrase << ": something was left in the output's folder";
  };
  // An empty region, and one of fewer than 10 landmarks (one column, 4 rows: 4 landmarks).
  refused(population.folder,
          settings({{vtkPlateDesignLogic::RegionBoxParameter, "1,1.01,0.5,0.501"}}),
          "region of contact is empty");
  const double da = 2.0 * M_PI / kAround, dt = 1.0 / (kAlong - 1);
  std::ostringstream small;
  small << 4.9 * da << "," << 5.1 * da << "," << 9.9 * dt << "," << 13.1 * dt;
  refused(population.folder, settings({{vtkPlateDesignLogic::RegionBoxParameter, small.str()}}),
          "selects 4 landmarks");
  refused(population.folder, settings({}), "no region of contact");
  refused(population.folder,
          settings({{vtkPlateDesignLogic::RegionBoxParameter, maskBox()},
                    {vtkPlateDesignLogic::RegionMaskParameter, "Anterior"}}),
          "give one region");
  refused(population.folder, settings({{vtkPlateDesignLogic::RegionMaskParameter, "Superior"}}),
          "no point array 'Superior'");
  refused(population.folder,
          settings({{vtkPlateDesignLogic::RegionBoxParameter, maskBox()},
                    {vtkPlateDesignLogic::PlatesParameter, "7"}}),
          "plates = 7 is more than the 6 subjects");
  // A folder that is not a TubularSSM output.
  const std::string notModel = freshFolder("not-a-model");
  std::ofstream(notModel + "/model.vtp") << "not a model\n";
  refused(notModel, settings({{vtkPlateDesignLogic::RegionBoxParameter, maskBox()}}),
          "is not a TubularSSM output");
  // An output folder of someone else's files stays as it was.
  const std::string foreign = freshFolder("foreign");
  std::ofstream(foreign + "/notes.txt") << "keep me\n";
  EXPECT_FALSE(logic->DesignPlates(population.folder.c_str(),
                                   settings({{vtkPlateDesignLogic::RegionBoxParameter, maskBox()}}),
                                   foreign.c_str()));
  EXPECT_NE(std::string(logic->GetErrorMessage()).find("did not write"), std::string::npos);
  EXPECT_EQ(fileText(foreign + "/notes.txt"), "keep me\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(foreign), fs::directory_iterator()), 1);
}

TEST(PlateDesign, CommandWritesPicturesAndTheReturnParameters)
{
  if (!renderingUnavailableReason().empty())
  {
    GTEST_SKIP() << "no display: " << renderingUnavailableReason();
  }
  const Population population = writeModelFolder("command-model", 4);
  const std::string base = freshFolder("command-out");
  const std::string out = base + "/plates", returns = base + "/returns.txt";
  const test::ProcessResult run = test::runProcess(
      PLATEDESIGN_EXECUTABLE, {population.folder, out, "--regionBox", maskBox(), "--plates", "3",
                               "--maxPlates", "6", "--returnparameterfile", returns});
  ASSERT_EQ(run.exitCode, 0) << run.err << run.out;
  for (const char* picture :
       {"fit-errors.png", "plates-facing.png", "plates-side.png", "clusters-shape-space.png"})
  {
    EXPECT_GT(fs::file_size(out + "/" + picture), 5000u) << picture;
    EXPECT_NE(fileText(out + "/index.html").find(picture), std::string::npos) << picture;
  }
  const std::string results = fileText(returns);
  EXPECT_NE(results.find("subjects = 12"), std::string::npos) << results;
  EXPECT_NE(results.find("regionLandmarks = 160"), std::string::npos) << results;
  // The shell command, refused: exit 1, the reason, nothing written.
  const test::ProcessResult bad = test::runProcess(
      TUBULAR_EXECUTABLE, {"plates", population.folder, base + "/other", "--noPictures"});
  EXPECT_EQ(bad.exitCode, 1);
  EXPECT_NE(bad.err.find("no region of contact"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(base + "/other"));
}

TEST(PlateDesign, DescribesItselfAsSlicerExpects)
{
  const test::ProcessResult r = test::runProcess(PLATEDESIGN_EXECUTABLE, {"--xml"});
  ASSERT_EQ(r.exitCode, 0);
  // The model folder: the first input of a file type, at index 0; the plates folder: the first
  // output, at index 1.
  const std::regex typed(
      "<(directory|file|table|pointfile|geometry|image)[ >][\\s\\S]*?<name>(\\w+)</name>"
      "[\\s\\S]*?<channel>(\\w+)</channel>(\\s*<index>(\\d)</index>)?");
  std::vector<std::pair<std::string, std::string>> inputs, outputs;
  for (auto it = std::sregex_iterator(r.out.begin(), r.out.end(), typed);
       it != std::sregex_iterator(); ++it)
  {
    ((*it)[3] == "input" ? inputs : outputs).emplace_back((*it)[2], (*it)[5]);
  }
  ASSERT_FALSE(inputs.empty());
  ASSERT_FALSE(outputs.empty());
  EXPECT_EQ(inputs.front(), (std::pair<std::string, std::string>("modelFolder", "0")));
  EXPECT_EQ(outputs.front(), (std::pair<std::string, std::string>("outputFolder", "1")));
  for (const char* expected :
       {"<string>\n      <name>regionBox</name>", "<string>\n      <name>regionMask</name>",
        "<name>regionCurve</name>"})
  {
    EXPECT_NE(r.out.find(expected), std::string::npos) << expected;
  }
  EXPECT_TRUE(std::regex_search(
      r.out, std::regex("<integer>\\s*<name>plates</name>[\\s\\S]*?<default>4</default>")));
  EXPECT_TRUE(std::regex_search(
      r.out, std::regex("<integer>\\s*<name>maxPlates</name>[\\s\\S]*?<default>20</default>")));
  EXPECT_TRUE(std::regex_search(r.out, std::regex("<pointfile[^>]*>\\s*<name>regionCurve</name>")));
}

TEST(PlateDesign, WithoutADisplayPicturesAreRefusedAtOnceAndNoPicturesWorks)
{
  const Population population = writeModelFolder("nodisplay-model", 2);
  const std::string base = freshFolder("nodisplay-out");
  const auto withoutDisplay = [](std::vector<std::string> arguments)
  {
    arguments.insert(arguments.begin(), {"-u", "DISPLAY", TUBULAR_EXECUTABLE});
    return test::runProcess("env", arguments);
  };
  const test::ProcessResult refused = withoutDisplay(
      {"plates", population.folder, base + "/plates", "--regionBox", maskBox(), "--plates", "2"});
  EXPECT_EQ(refused.exitCode, 1);
  EXPECT_NE(refused.err.find("xvfb-run -a"), std::string::npos) << refused.err;
  EXPECT_FALSE(fs::exists(base + "/plates"));
  const test::ProcessResult done =
      withoutDisplay({"plates", population.folder, base + "/plates", "--regionBox", maskBox(),
                      "--plates", "2", "--noPictures"});
  EXPECT_EQ(done.exitCode, 0) << done.err;
  EXPECT_TRUE(fs::exists(base + "/plates/fit.csv"));
  EXPECT_FALSE(fs::exists(base + "/plates/fit-errors.png"));
}

TEST(PlateDesign, EachPlateIsShownOnItsOwnClustersMeanOutsideItByTheGap)
{
  // The three size groups' plates, each placed on the mean of its cluster: every vertex of the
  // plate lies at least the gap outside that bone (signed distance by VTK's own implicit
  // distance), and not far beyond it; the small group's bone is smaller than the large one's.
  const Population population = writeModelFolder("shown-model");
  const std::string out = freshFolder("shown-out") + "/plates";
  vtkNew<vtkPlateDesignLogic> logic;
  ASSERT_TRUE(logic->DesignPlates(population.folder.c_str(),
                                  settings({{vtkPlateDesignLogic::RegionBoxParameter, maskBox()}}),
                                  out.c_str()))
      << logic->GetErrorMessage();
  const ShapeModelFolder model = readShapeModelFolder(population.folder);
  platedesign::RegionSpec spec;
  std::array<double, 4> box{};
  std::istringstream boxText(maskBox());
  for (double& v : box)
  {
    std::string cell;
    std::getline(boxText, cell, ',');
    v = std::stod(cell);
  }
  spec.box = box;
  const std::vector<int> region = platedesign::selectRegion(model, spec);
  const Faces faces = platedesign::regionFaces(model, region);
  const std::vector<int> clusters = clustersOf(out + "/clusters.csv");
  const double gap = 0.5;
  std::vector<double> sizes;
  for (int k = 1; k <= 3; ++k)
  {
    std::vector<int> members;
    for (int i = 0; i < static_cast<int>(clusters.size()); ++i)
    {
      if (clusters[i] == k)
      {
        members.push_back(i);
      }
    }
    ASSERT_FALSE(members.empty());
    const TriangleMesh plate =
        toTriangleMesh(readSurface(out + "/plate-" + std::to_string(k) + ".vtp"));
    const platedesign::PlateOnBone shown =
        platedesign::plateOnClusterMean(model, members, region, faces, plate.V, gap);
    vtkNew<vtkImplicitPolyDataDistance> distance;
    distance->SetInput(toPolyData(shown.bone));
    double least = 1e300, most = -1e300;
    for (int v = 0; v < shown.plate.vertexCount(); ++v)
    {
      const double d =
          distance->EvaluateFunction(shown.plate.V(v, 0), shown.plate.V(v, 1), shown.plate.V(v, 2));
      least = std::min(least, d);
      most = std::max(most, d);
    }
    std::cout << "plate " << k << ": " << members.size() << " subjects, clearance " << least
              << " to " << most << " mm\n";
    EXPECT_GE(least, gap - 1e-6) << "plate " << k << " lies partly inside its bone";
    EXPECT_NEAR(shown.smallestClearance, least, 1e-6);
    EXPECT_LT(most, gap + 1.5) << "plate " << k << " floats off its bone";
    const Eigen::RowVector3d c = shown.bone.V.colwise().mean();
    sizes.push_back(std::sqrt((shown.bone.V.rowwise() - c).squaredNorm() / shown.bone.V.rows()));
  }
  std::sort(sizes.begin(), sizes.end());
  EXPECT_GT(sizes[2] / sizes[0], 1.1) << "the plates are not shown on their own clusters' bones";
}
