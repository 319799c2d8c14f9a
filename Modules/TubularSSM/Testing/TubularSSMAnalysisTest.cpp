// TubularSSMAnalysis through a real TubularSSM model: two groups of tubes differing by 10 % in
// radius are told apart at nearly every landmark; the report's files; refusals.

#include "Core/Random.h"
#include "Rendering/DisplayCheck.h"
#include "RunProcess.h"
#include "SSMAnalysis.h"
#include "Scene/vtkTubularParameterNode.h"
#include "Scene/vtkTubularShapeModelNode.h"
#include "TubularSSMTestSupport.h"
#include "vtkTubularSSMAnalysisLogic.h"
#include "vtkTubularSSMLogic.h"

#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkImageData.h>
#include <vtkMath.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <array>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <unistd.h>

using namespace tubular;
using namespace tubular::test;
namespace fs = std::filesystem;

namespace
{

std::string text(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// 6 + 6 tapered elliptic tubes, the second group 10 % larger in radius (or in length), 2 %
// spread, moved rigidly.
std::string twoGroupModel(bool byLength)
{
  static std::string models[2];
  std::string& model = models[byLength ? 1 : 0];
  if (!model.empty())
  {
    return model;
  }
  const std::string in = freshFolder(byLength ? "analysis-length-in" : "analysis-in");
  Random random(5);
  std::string table = "id,group\n";
  for (int i = 0; i < 12; ++i)
  {
    const double scale = (i < 6 ? 1.0 : 1.1) * (1.0 + 0.02 * random.uniform(-1, 1));
    TriangleMesh tube = taperedEllipticTube(28, 30, byLength ? 80.0 * scale : 80.0);
    if (!byLength)
    {
      tube.V.col(0) *= scale;
      tube.V.col(1) *= scale;
    }
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(random.uniform(-0.3, 0.3), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const std::string id = "tube-" + std::to_string(10 + i);
    writeSurface(toPolyData(movedAndRenumbered(tube, R, Eigen::Vector3d(i, -i, 0), i)),
                 in + "/" + id + ".vtk");
    table +=
        id + "," + (byLength ? (i < 6 ? "short" : "long") : (i < 6 ? "narrow" : "wide")) + "\n";
  }
  writeText(in + "/subjects.csv", table);
  model = freshFolder(byLength ? "analysis-length-model" : "analysis-model") + "/model";
  vtkNew<vtkTubularSSMLogic> logic;
  auto p = vtkSmartPointer<vtkTubularParameterNode>::New();
  logic->SetDefaultParameters(p);
  p->SetParameter(vtkTubularSSMLogic::LevelsParameter, "1");
  p->SetParameter(vtkTubularSSMLogic::MaxIterationsParameter, "100");
  p->SetParameter(vtkTubularSSMLogic::ThreadsParameter, "2");
  if (!logic->BuildModel(in.c_str(), "", p, model.c_str()))
  {
    ADD_FAILURE() << logic->GetErrorMessage();
  }
  return model;
}

vtkSmartPointer<vtkTubularParameterNode>
settings(std::initializer_list<std::pair<const char*, const char*>> values)
{
  auto p = vtkSmartPointer<vtkTubularParameterNode>::New();
  vtkNew<vtkTubularSSMAnalysisLogic> logic;
  logic->SetDefaultParameters(p);
  p->SetParameter(vtkTubularSSMAnalysisLogic::PermutationsParameter, "999");
  p->SetParameter(vtkTubularSSMAnalysisLogic::SamplesParameter, "20");
  p->SetParameter(vtkTubularSSMAnalysisLogic::ModesParameter, "3");
  p->SetParameter(vtkTubularSSMAnalysisLogic::PicturesParameter,
                  renderingUnavailableReason().empty() ? "true" : "false");
  for (const auto& [name, value] : values)
  {
    p->SetParameter(name, value);
  }
  return p;
}

} // namespace

TEST(TubularSSMAnalysis, GroupsDifferingInRadiusAreToldApartAndTheReportIsComplete)
{
  const std::string model = twoGroupModel(false);
  const std::string out = freshFolder("analysis-out") + "/report";
  vtkNew<vtkTubularSSMAnalysisLogic> logic;
  ASSERT_TRUE(logic->Analyze(model.c_str(), "", settings({}), out.c_str()))
      << logic->GetErrorMessage();
  std::cout << logic->GetReport();
  EXPECT_EQ(logic->GetNumberOfComparisons(), 1);
  // The model's length in mm is the arc length of the tubes' centre curve (x and y scaled by
  // 1.0 and 1.1 in the two groups: 1.05 on average), computed here from the curve itself.
  {
    double arc = 0.0;
    Eigen::Vector3d previous = Eigen::Vector3d::Zero();
    for (int i = 0; i <= 20000; ++i)
    {
      const double t = i / 20000.0, L = 80.0;
      const Eigen::Vector3d c(1.05 * (0.12 * L * std::sin(M_PI * t) + 0.05 * L * t * t),
                              1.05 * 0.08 * L * t * t * t, L * t);
      arc += i > 0 ? (c - previous).norm() : 0.0;
      previous = c;
    }
    const nlohmann::json summary = nlohmann::json::parse(text(model + "/summary.json"));
    std::cout << "mean length " << summary["meanLengthMm"] << " mm, centre curve " << arc
              << " mm\n";
    EXPECT_NEAR(summary["meanLengthMm"].get<double>(), arc, 1.0);
  }
  // The per-subject correspondence pictures: 12 subjects, six a picture, linked from the page;
  // each shows the grid's colours (hues of the angle round the tube).
  if (std::getenv("DISPLAY"))
  {
    const std::string page = text(out + "/index.html");
    for (const char* picture : {"correspondence-1.png", "correspondence-2.png"})
    {
      ASSERT_TRUE(fs::exists(out + "/" + picture)) << picture;
      EXPECT_NE(page.find(picture), std::string::npos) << picture;
    }
    EXPECT_FALSE(fs::exists(out + "/correspondence-3.png"));
    vtkNew<vtkPNGReader> reader;
    reader->SetFileName((out + "/correspondence-1.png").c_str());
    reader->Update();
    vtkImageData* image = reader->GetOutput();
    std::array<int, 6> hues{};
    for (vtkIdType k = 0; k < image->GetNumberOfPoints(); ++k)
    {
      double rgb[3], hsv[3];
      for (int c = 0; c < 3; ++c)
      {
        rgb[c] = image->GetPointData()->GetScalars()->GetComponent(k, c) / 255.0;
      }
      vtkMath::RGBToHSV(rgb, hsv);
      if (hsv[1] > 0.4 && hsv[2] > 0.3)
      {
        ++hues[std::min(5, static_cast<int>(hsv[0] * 6.0))];
      }
    }
    // One view shows about half the way round: at least three sixths of the hue wheel.
    const int shown =
        static_cast<int>(std::count_if(hues.begin(), hues.end(), [](int n) { return n > 100; }));
    EXPECT_GE(shown, 3) << "the correspondence picture does not show the grid's colours";
  }
  vtkSmartPointer<vtkPolyData> groups = readSurface(out + "/groups.vtp");
  const int np = static_cast<int>(groups->GetNumberOfPoints());
  for (const char* name : {"HotellingT2", "PValue", "PValueCorrected", "Significant"})
  {
    ASSERT_NE(groups->GetPointData()->GetArray(name), nullptr) << name;
  }
  ASSERT_NE(groups->GetPointData()->GetArray("MeanDifference"), nullptr);
  EXPECT_EQ(groups->GetPointData()->GetArray("MeanDifference")->GetNumberOfComponents(), 3);
  vtkDataArray* significant = groups->GetPointData()->GetArray("Significant");
  int count = 0;
  for (int k = 0; k < np; ++k)
  {
    count += significant->GetComponent(k, 0) > 0.5;
  }
  EXPECT_EQ(count, logic->GetNumberOfDiscoveries());
  EXPECT_GE(count, 0.9 * np) << count << " of " << np;
  EXPECT_TRUE(fs::exists(out + "/groups-narrow-vs-wide.vtp"));
  // quality.csv: the exact header, one row per mode.
  const std::string quality = text(out + "/quality.csv");
  EXPECT_EQ(quality.substr(0, quality.find('\n')),
            "modes,compactness,compactness_se,compactness_fraction,reconstruction_mm,"
            "reconstruction_se,generalization_mm,generalization_se,specificity_mm,specificity_se");
  EXPECT_EQ(std::count(quality.begin(), quality.end(), '\n'), 4);
  EXPECT_TRUE(fs::exists(out + "/covariance.vtp"));
  EXPECT_TRUE(fs::exists(out + "/mode-1-plus3sd.vtp"));
  // Every file the page refers to exists.
  const std::string html = text(out + "/index.html");
  const std::regex reference("(?:src|href)=\"([^\"]+)\"");
  int references = 0;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), reference);
       it != std::sregex_iterator(); ++it, ++references)
  {
    EXPECT_TRUE(fs::exists(out + "/" + (*it)[1].str())) << (*it)[1];
  }
  EXPECT_GE(references, 4);
  // 6 against 6: all C(12, 6) = 924 labellings, and a labelling and its complement give the same
  // T^2, so no p is below 2 / 924.
  EXPECT_NE(html.find("the smallest possible p is 0.00216"), std::string::npos);
  // Seeded: the same p-values again.
  const std::string again = freshFolder("analysis-again") + "/report";
  ASSERT_TRUE(logic->Analyze(model.c_str(), "",
                             settings({{vtkTubularSSMAnalysisLogic::QualityParameter, "false"},
                                       {vtkTubularSSMAnalysisLogic::PicturesParameter, "false"}}),
                             again.c_str()));
  vtkSmartPointer<vtkPolyData> second = readSurface(again + "/groups.vtp");
  for (int k = 0; k < np; ++k)
  {
    ASSERT_EQ(second->GetPointData()->GetArray("PValue")->GetComponent(k, 0),
              groups->GetPointData()->GetArray("PValue")->GetComponent(k, 0));
  }
  EXPECT_FALSE(fs::exists(again + "/quality.csv"));
}

namespace
{

// A file's points and one of its point arrays as stored (VTK's reader alone: no conversion).
struct Stored
{
  Eigen::Matrix<double, Eigen::Dynamic, 3> points;
  Eigen::MatrixXd values;
};

Stored stored(const std::string& path, const char* array, const char* field = nullptr)
{
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkPolyData* poly = reader->GetOutput();
  Stored s;
  s.points.resize(poly->GetNumberOfPoints(), 3);
  for (vtkIdType k = 0; k < poly->GetNumberOfPoints(); ++k)
  {
    double p[3];
    poly->GetPoint(k, p);
    s.points.row(k) << p[0], p[1], p[2];
  }
  vtkDataArray* a =
      field ? poly->GetFieldData()->GetArray(field) : poly->GetPointData()->GetArray(array);
  if (a)
  {
    s.values.resize(a->GetNumberOfTuples(), a->GetNumberOfComponents());
    for (vtkIdType k = 0; k < a->GetNumberOfTuples(); ++k)
    {
      for (int c = 0; c < a->GetNumberOfComponents(); ++c)
      {
        s.values(k, c) = a->GetComponent(k, c);
      }
    }
  }
  return s;
}

} // namespace

TEST(TubularSSMAnalysis, EveryVectorAndTensorArrayFollowsItsFilesSpace)
{
  // Read back with VTK alone, the files are LPS: the group mean difference and the landmark
  // covariance computed from the corresponded files as stored (LPS points, LPS SubjectToModel)
  // equal the MeanDifference and Covariance arrays as stored.
  const std::string model = twoGroupModel(false);
  const std::string out = freshFolder("analysis-lps") + "/report";
  vtkNew<vtkTubularSSMAnalysisLogic> logic;
  ASSERT_TRUE(logic->Analyze(model.c_str(), "",
                             settings({{vtkTubularSSMAnalysisLogic::QualityParameter, "false"},
                                       {vtkTubularSSMAnalysisLogic::PicturesParameter, "false"}}),
                             out.c_str()))
      << logic->GetErrorMessage();
  std::vector<Eigen::Matrix<double, Eigen::Dynamic, 3>> subjects;
  for (int i = 0; i < 12; ++i)
  {
    const std::string file = model + "/corresponded/tube-" + std::to_string(10 + i) + ".vtp";
    const Stored points = stored(file, nullptr, arrays::SubjectToModel);
    ASSERT_EQ(points.values.cols(), 16);
    Eigen::Matrix4d m;
    for (int r = 0; r < 4; ++r)
    {
      for (int c = 0; c < 4; ++c)
      {
        m(r, c) = points.values(0, 4 * r + c);
      }
    }
    subjects.push_back((points.points * m.topLeftCorner<3, 3>().transpose()).rowwise() +
                       m.topRightCorner<3, 1>().transpose());
  }
  const Eigen::Index np = subjects.front().rows();
  Eigen::Matrix<double, Eigen::Dynamic, 3> narrow = Eigen::Matrix<double, Eigen::Dynamic, 3>::Zero(
                                               np, 3),
                                           wide = narrow, all = narrow;
  for (int i = 0; i < 12; ++i)
  {
    (i < 6 ? narrow : wide) += subjects[i] / 6.0;
    all += subjects[i] / 12.0;
  }
  const Stored difference = stored(out + "/groups.vtp", "MeanDifference");
  ASSERT_EQ(difference.values.rows(), np);
  EXPECT_LT((difference.values - (narrow - wide)).cwiseAbs().maxCoeff(), 1e-6);
  // The mean the arrays sit on is the LPS mean too.
  EXPECT_LT((difference.points - all).cwiseAbs().maxCoeff(), 1e-6);
  const Stored covariance = stored(out + "/covariance.vtp", "Covariance");
  ASSERT_EQ(covariance.values.cols(), 9);
  double worst = 0.0, scale = 0.0;
  for (Eigen::Index k = 0; k < np; k += 7)
  {
    Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
    for (int i = 0; i < 12; ++i)
    {
      const Eigen::Vector3d d = (subjects[i].row(k) - all.row(k)).transpose();
      C += d * d.transpose() / 11.0;
    }
    for (int c = 0; c < 9; ++c)
    {
      worst = std::max(worst, std::abs(covariance.values(k, c) - C(c / 3, c % 3)));
      scale = std::max(scale, std::abs(C(c / 3, c % 3)));
    }
  }
  EXPECT_LT(worst, 1e-6 * scale) << "largest entry " << scale;
}

TEST(TubularSSMAnalysis, EachCovarianceGlyphIsItsOwnLandmarksOneSdEllipsoid)
{
  // Five landmarks with covariances of their own: glyph k squared is landmark k's covariance,
  // not a mixture of its neighbours' rows of the n_p x 9 matrix.
  Random random(3);
  Eigen::MatrixXd covariances(5, 9);
  std::vector<Eigen::Matrix3d> truth;
  for (int k = 0; k < 5; ++k)
  {
    Eigen::Matrix3d A = Eigen::Matrix3d::NullaryExpr([&] { return random.uniform(-1.0, 1.0); });
    const Eigen::Matrix3d C = A * A.transpose() + (k + 1) * Eigen::Matrix3d::Identity();
    truth.push_back(C);
    covariances.row(k) = Eigen::Map<const Eigen::Matrix<double, 1, 9>>(C.data());
  }
  for (int k = 0; k < 5; ++k)
  {
    const Eigen::Matrix3d root = ssm::covarianceGlyph(covariances, k);
    EXPECT_LT((root * root - truth[k]).norm(), 1e-10 * truth[k].norm()) << k;
  }
}

TEST(TubularSSMAnalysis, RefusesWhatItCannotAnalyzeAndWritesNothing)
{
  const std::string model = twoGroupModel(false);
  const std::string base = freshFolder("analysis-bad");
  vtkNew<vtkTubularSSMAnalysisLogic> logic;
  const auto refused = [&](const std::string& folder, vtkSmartPointer<vtkTubularParameterNode> p,
                           const std::string& phrase)
  {
    EXPECT_FALSE(logic->Analyze(folder.c_str(), "", p, (base + "/report").c_str())) << phrase;
    EXPECT_NE(std::string(logic->GetErrorMessage()).find(phrase), std::string::npos)
        << logic->GetErrorMessage();
    EXPECT_TRUE(fs::is_empty(base)) << phrase;
  };
  refused(model,
          settings({{vtkTubularSSMAnalysisLogic::GroupAParameter, "narrow"},
                    {vtkTubularSSMAnalysisLogic::GroupBParameter, "tall"}}),
          "group 'tall' has no subject");
  refused(model, settings({{vtkTubularSSMAnalysisLogic::TestParameter, "paired"}}),
          "needs at least 4 pairs");
  refused(base, settings({}), "is not a TubularSSM output");
  // From a scene node: the node names its folder; a node TubularSSM did not fill is refused.
  vtkNew<vtkTubularShapeModelNode> node;
  node->SetName("ShapeModel");
  EXPECT_FALSE(logic->AnalyzeNode(node, "", settings({}), (base + "/report").c_str()));
  EXPECT_NE(std::string(logic->GetErrorMessage()).find("no TubularSSM.OutputFolder"),
            std::string::npos);
  node->SetAttribute("TubularSSM.OutputFolder", model.c_str());
  EXPECT_TRUE(
      logic->AnalyzeNode(node, "",
                         settings({{vtkTubularSSMAnalysisLogic::QualityParameter, "false"},
                                   {vtkTubularSSMAnalysisLogic::PicturesParameter, "false"}}),
                         (base + "/report").c_str()))
      << logic->GetErrorMessage();
  EXPECT_TRUE(fs::exists(base + "/report/groups.vtp"));
}

TEST(TubularSSMAnalysis, GroupsDifferingInLengthAreToldApartAtMostLandmarks)
{
  const std::string model = twoGroupModel(true);
  const std::string out = freshFolder("analysis-length-out") + "/report";
  vtkNew<vtkTubularSSMAnalysisLogic> logic;
  ASSERT_TRUE(logic->Analyze(model.c_str(), "",
                             settings({{vtkTubularSSMAnalysisLogic::QualityParameter, "false"},
                                       {vtkTubularSSMAnalysisLogic::PicturesParameter, "false"}}),
                             out.c_str()))
      << logic->GetErrorMessage();
  std::cout << logic->GetReport();
  const int np =
      static_cast<int>(readSurface(out + "/groups-long-vs-short.vtp")->GetNumberOfPoints());
  EXPECT_GE(logic->GetNumberOfDiscoveries(), 0.7 * np);
}

TEST(TubularSSMAnalysis, TheReportSaysWhichTestAndWhyAndWhomAPairedTestLeftOut)
{
  // Five pairs across the groups and one subject of each group without a pair: auto chooses the
  // unpaired test and names the two; the paired test asked for uses the five pairs and names
  // the two it leaves out.
  const std::string model = twoGroupModel(false);
  const std::string base = freshFolder("analysis-pairs");
  std::string table = "id,group,pair\n";
  for (int i = 0; i < 12; ++i)
  {
    const bool narrow = i < 6;
    const int partner = narrow ? i : i - 6;
    table += "tube-" + std::to_string(10 + i) + "," + (narrow ? "narrow" : "wide") + "," +
             (partner < 5 ? "person-" + std::to_string(partner) : std::string()) + "\n";
  }
  writeText(base + "/subjects.csv", table);
  vtkNew<vtkTubularSSMAnalysisLogic> logic;
  const auto run = [&](const char* test, const std::string& out)
  {
    EXPECT_TRUE(logic->Analyze(model.c_str(), (base + "/subjects.csv").c_str(),
                               settings({{vtkTubularSSMAnalysisLogic::TestParameter, test},
                                         {vtkTubularSSMAnalysisLogic::QualityParameter, "false"},
                                         {vtkTubularSSMAnalysisLogic::PicturesParameter, "false"}}),
                               out.c_str()))
        << logic->GetErrorMessage();
    return nlohmann::json::parse(text(out + "/summary.json"))["comparisons"][0];
  };
  const nlohmann::json automatic = run("auto", base + "/auto");
  EXPECT_FALSE(automatic["paired"].get<bool>());
  EXPECT_EQ(automatic["testReason"],
            "unpaired (--test auto): 2 of the 12 subjects have no pair in the other group "
            "(tube-15, tube-21); --test paired would test the 5 complete pairs and leave those "
            "out");
  EXPECT_TRUE(automatic["leftOut"].empty());
  EXPECT_NE(automatic["statistic"].get<std::string>().find("Welch"), std::string::npos);
  const std::string autoPage = text(base + "/auto/index.html");
  EXPECT_NE(autoPage.find("Welch form"), std::string::npos);
  EXPECT_NE(autoPage.find("Test: unpaired (--test auto): 2 of the 12"), std::string::npos);
  EXPECT_NE(std::string(logic->GetReport()).find("test: unpaired (--test auto)"), std::string::npos)
      << logic->GetReport();
  const nlohmann::json paired = run("paired", base + "/paired");
  EXPECT_TRUE(paired["paired"].get<bool>());
  EXPECT_EQ(paired["subjects"][0].get<int>(), 5);
  EXPECT_EQ(paired["leftOut"].get<std::vector<std::string>>(),
            (std::vector<std::string>{"tube-15", "tube-21"}));
  EXPECT_NE(text(base + "/paired/index.html")
                .find("Left out of the paired test (no pair in the other group): tube-15, "
                      "tube-21."),
            std::string::npos);
  EXPECT_NE(std::string(logic->GetReport())
                .find("left out of the paired test (no pair): tube-15, tube-21"),
            std::string::npos)
      << logic->GetReport();
}

TEST(TubularSSMAnalysis, ShapeIsRegressedOnACovariateOfTheTable)
{
  // The model's tubes have their cross-section scaled by a factor per subject (1.0 or 1.1, each
  // times 1 +- 2 %), drawn here again from the same seed. Regressed on that factor, nearly every
  // landmark follows it; on a covariate balanced across the groups (the same values in both),
  // few do. A subject without a number is left out and named.
  const std::string model = twoGroupModel(false);
  const std::string base = freshFolder("analysis-covariate");
  Random random(5);
  std::string table = "id,scale,shoe\n";
  const int shoe[12] = {1, 4, 5, 8, 9, 12, 2, 3, 6, 7, 10, 11};
  for (int i = 0; i < 12; ++i)
  {
    const double scale = (i < 6 ? 1.0 : 1.1) * (1.0 + 0.02 * random.uniform(-1, 1));
    random.uniform(-0.3, 0.3); // the rotation
    table += "tube-" + std::to_string(10 + i) + "," +
             (i == 3 ? std::string("unknown") : std::to_string(scale)) + "," +
             std::to_string(shoe[i]) + "\n";
  }
  writeText(base + "/subjects.csv", table);
  vtkNew<vtkTubularSSMAnalysisLogic> logic;
  const auto run = [&](const char* covariate, const std::string& out)
  {
    EXPECT_TRUE(
        logic->Analyze(model.c_str(), (base + "/subjects.csv").c_str(),
                       settings({{vtkTubularSSMAnalysisLogic::CovariateParameter, covariate},
                                 {vtkTubularSSMAnalysisLogic::QualityParameter, "false"},
                                 {vtkTubularSSMAnalysisLogic::PicturesParameter, "false"}}),
                       out.c_str()))
        << logic->GetErrorMessage();
    return nlohmann::json::parse(text(out + "/summary.json"))["covariate"];
  };
  const nlohmann::json scale = run("scale", base + "/scale");
  vtkSmartPointer<vtkPolyData> map = readSurface(base + "/scale/covariate-scale.vtp");
  const int np = static_cast<int>(map->GetNumberOfPoints());
  std::cout << "scale: " << scale.dump() << "\n";
  EXPECT_EQ(scale["subjects"].get<int>(), 11);
  EXPECT_EQ(scale["leftOut"].get<std::vector<std::string>>(), std::vector<std::string>{"tube-13"});
  EXPECT_GE(scale["discoveries"].get<int>(), 0.7 * np);
  for (const char* name : {"Slope", "RSquared", "PValue", "PValueCorrected", "Significant"})
  {
    EXPECT_NE(map->GetPointData()->GetArray(name), nullptr) << name;
  }
  // The slope points away from the tube's axis (a larger factor, a wider tube): at most
  // landmarks it has a positive component along the landmark's offset from its ring's centre.
  vtkDataArray* slope = map->GetPointData()->GetArray("Slope");
  int outward = 0, rings = 0;
  {
    vtkDataArray* uv = map->GetPointData()->GetArray("CylindricalCoordinates");
    std::map<double, std::vector<int>> ring;
    for (int k = 0; k < np; ++k)
    {
      ring[uv->GetComponent(k, 1)].push_back(k);
    }
    for (const auto& [v, members] : ring)
    {
      Eigen::Vector3d centre = Eigen::Vector3d::Zero();
      for (int k : members)
      {
        centre += Eigen::Vector3d(map->GetPoint(k)) / members.size();
      }
      for (int k : members)
      {
        const Eigen::Vector3d offset = Eigen::Vector3d(map->GetPoint(k)) - centre;
        outward += offset.dot(Eigen::Vector3d(slope->GetTuple3(k))) > 0.0;
      }
      ++rings;
    }
  }
  EXPECT_GT(rings, 3);
  EXPECT_GE(outward, 0.9 * np);
  EXPECT_NE(text(base + "/scale/index.html").find("Left out (no number in the column): tube-13"),
            std::string::npos);
  EXPECT_NE(std::string(logic->GetReport()).find("shape against scale (11 subjects)"),
            std::string::npos)
      << logic->GetReport();
  // With pictures: the maps in 3D and on the flat view, linked from the page.
  if (std::getenv("DISPLAY"))
  {
    ASSERT_TRUE(logic->Analyze(model.c_str(), (base + "/subjects.csv").c_str(),
                               settings({{vtkTubularSSMAnalysisLogic::CovariateParameter, "scale"},
                                         {vtkTubularSSMAnalysisLogic::QualityParameter, "false"}}),
                               (base + "/pictures").c_str()))
        << logic->GetErrorMessage();
    const std::string page = text(base + "/pictures/index.html");
    for (const char* picture : {"covariate-scale.png", "covariate-scale-flat.png"})
    {
      EXPECT_TRUE(fs::exists(base + "/pictures/" + picture)) << picture;
      EXPECT_NE(page.find(picture), std::string::npos) << picture;
    }
  }
  const nlohmann::json balanced = run("shoe", base + "/shoe");
  std::cout << "shoe: " << balanced.dump() << "\n";
  EXPECT_EQ(balanced["subjects"].get<int>(), 12);
  EXPECT_LE(balanced["discoveries"].get<int>(), 0.2 * np);
  // Refusals: a column the table does not have, and a covariate without a table.
  EXPECT_FALSE(logic->Analyze(model.c_str(), (base + "/subjects.csv").c_str(),
                              settings({{vtkTubularSSMAnalysisLogic::CovariateParameter, "age"}}),
                              (base + "/age").c_str()));
  EXPECT_NE(std::string(logic->GetErrorMessage()).find("has no column 'age'"), std::string::npos)
      << logic->GetErrorMessage();
  EXPECT_FALSE(fs::exists(base + "/age"));
  EXPECT_FALSE(logic->Analyze(model.c_str(), "",
                              settings({{vtkTubularSSMAnalysisLogic::CovariateParameter, "age"}}),
                              (base + "/none").c_str()));
  EXPECT_NE(std::string(logic->GetErrorMessage()).find("give the table"), std::string::npos)
      << logic->GetErrorMessage();
}

TEST(TubularSSMAnalysis, DescribesItselfAsSlicerExpects)
{
  const ProcessResult r = runProcess(TUBULARSSMANALYSIS_EXECUTABLE, {"--xml"});
  ASSERT_EQ(r.exitCode, 0);
  // The model folder: the first input of a file type at index 0; the report folder the first
  // output at index 1; the subject table an optional input <file> named subjectTable.
  const std::regex typed(
      "<(directory|file|table|pointfile|geometry|image)[ >][\\s\\S]*?<name>(\\w+)</name>"
      "[\\s\\S]*?<channel>(\\w+)</channel>(\\s*<index>(\\d)</index>)?");
  std::vector<std::pair<std::string, std::string>> inputs, outputs;
  std::vector<std::string> inputFiles;
  for (auto it = std::sregex_iterator(r.out.begin(), r.out.end(), typed);
       it != std::sregex_iterator(); ++it)
  {
    ((*it)[3] == "input" ? inputs : outputs).emplace_back((*it)[2], (*it)[5]);
    if ((*it)[1] == "file" && (*it)[3] == "input")
    {
      inputFiles.push_back((*it)[2]);
    }
  }
  ASSERT_FALSE(inputs.empty());
  ASSERT_FALSE(outputs.empty());
  EXPECT_EQ(inputs.front(), (std::pair<std::string, std::string>("modelFolder", "0")));
  EXPECT_EQ(outputs.front(), (std::pair<std::string, std::string>("outputFolder", "1")));
  EXPECT_EQ(inputFiles, std::vector<std::string>{"subjectTable"});
  for (const char* option : {"groupA", "groupB", "test", "permutations", "alpha", "seed"})
  {
    EXPECT_NE(r.out.find(std::string("<name>") + option + "</name>"), std::string::npos) << option;
  }
}

TEST(TubularSSMAnalysis, ANewSubjectIsFittedAndAnUnusualOneStandsOut)
{
  const std::string model = twoGroupModel(false);
  const std::string in = freshFolder("fit-in");
  // A typical tube (between the two groups' radii) and an unusual one (radius 1.4 x).
  for (const auto& [name, scale] :
       std::vector<std::pair<std::string, double>>{{"typical", 1.05}, {"unusual", 1.4}})
  {
    TriangleMesh tube = taperedEllipticTube(28, 30);
    tube.V.col(0) *= scale;
    tube.V.col(1) *= scale;
    const Eigen::Matrix3d R = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    writeSurface(toPolyData(movedAndRenumbered(tube, R, Eigen::Vector3d(3, 2, 1), 7)),
                 in + "/" + name + ".vtk");
  }
  vtkNew<vtkTubularSSMAnalysisLogic> logic;
  const std::string typical = freshFolder("fit-typical") + "/fit";
  ASSERT_TRUE(logic->FitSubject(model.c_str(), (in + "/typical.vtk").c_str(), "R", typical.c_str()))
      << logic->GetErrorMessage();
  std::cout << logic->GetReport();
  const double typicalDistance = logic->GetMahalanobis(),
               typicalResidual = logic->GetResidualMean();
  const std::string unusual = freshFolder("fit-unusual") + "/fit";
  ASSERT_TRUE(logic->FitSubject(model.c_str(), (in + "/unusual.vtk").c_str(), "R", unusual.c_str()))
      << logic->GetErrorMessage();
  std::cout << logic->GetReport();
  EXPECT_LT(typicalDistance, 2.0);
  EXPECT_GT(logic->GetMahalanobis(), 3.0 * typicalDistance);
  EXPECT_LT(typicalResidual, 0.5);
  const nlohmann::json summary = nlohmann::json::parse(text(unusual + "/fit.json"));
  EXPECT_EQ(summary["modelSubjectsFarther"].get<int>(), 0);
  vtkSmartPointer<vtkPolyData> fitted = readSurface(unusual + "/fit.vtp");
  ASSERT_NE(fitted->GetPointData()->GetArray("Residual"), nullptr);
  EXPECT_EQ(fitted->GetNumberOfPoints(), readSurface(model + "/model.vtp")->GetNumberOfPoints());
  EXPECT_EQ(text(unusual + "/coefficients.csv").substr(0, 27), "mode,coefficient_sd,fitted\n");
  // A subject of the model refitted gets its own coefficients back (scores.csv).
  const std::string modelInput =
      (fs::temp_directory_path() / ("tubularssm-" + std::to_string(::getpid()) + "-analysis-in"))
          .string();
  const std::string again = freshFolder("fit-again") + "/fit";
  ASSERT_TRUE(
      logic->FitSubject(model.c_str(), (modelInput + "/tube-13.vtk").c_str(), "R", again.c_str()))
      << logic->GetErrorMessage();
  const nlohmann::json refit = nlohmann::json::parse(text(again + "/fit.json"));
  std::istringstream scores(text(model + "/scores.csv"));
  std::string line, own;
  while (std::getline(scores, line))
  {
    own = line.rfind("tube-13,", 0) == 0 ? line : own;
  }
  ASSERT_FALSE(own.empty());
  // id,group,side,b1,...
  std::vector<double> b;
  std::istringstream cells(own);
  std::string cell;
  for (int column = 0; std::getline(cells, cell, ','); ++column)
  {
    if (column >= 3)
    {
      b.push_back(std::stod(cell));
    }
  }
  std::cout << "tube-13: own b1 " << b[0] << ", refitted " << refit["coefficientsSD"][0] << "\n";
  EXPECT_NEAR(refit["coefficientsSD"][0].get<double>(), b[0], 0.05);
  // A missing subject: refused by name, nothing written.
  const std::string refused = freshFolder("fit-refused") + "/fit";
  EXPECT_FALSE(
      logic->FitSubject(model.c_str(), (in + "/absent.vtk").c_str(), "R", refused.c_str()));
  EXPECT_NE(std::string(logic->GetErrorMessage()).find("absent.vtk"), std::string::npos);
  EXPECT_FALSE(fs::exists(refused));
}

TEST(TubularSSMAnalysis, WithoutADisplayPicturesAreRefusedAtOnceAndNoPicturesWorks)
{
  const std::string model = twoGroupModel(false);
  const std::string base = freshFolder("analysis-nodisplay");
  const auto withoutDisplay = [](std::vector<std::string> arguments)
  {
    arguments.insert(arguments.begin(), {"-u", "DISPLAY", TUBULAR_EXECUTABLE});
    return runProcess("env", arguments);
  };
  const ProcessResult refused =
      withoutDisplay({"ssm", "analyze", model, base + "/report", "--permutations", "99"});
  EXPECT_EQ(refused.exitCode, 1);
  EXPECT_NE(refused.err.find("xvfb-run -a"), std::string::npos) << refused.err;
  EXPECT_FALSE(fs::exists(base + "/report"));
  const ProcessResult done =
      withoutDisplay({"ssm", "analyze", model, base + "/report", "--permutations", "99",
                      "--noPictures", "--noQuality"});
  EXPECT_EQ(done.exitCode, 0) << done.err;
  EXPECT_TRUE(fs::exists(base + "/report/groups.vtp"));
}
