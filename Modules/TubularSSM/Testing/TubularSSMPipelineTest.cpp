// TubularSSM end to end through its logic: poses recovered, left subjects mirrored, the cache,
// determinism, skipped subjects and refusals.

#include "Core/Random.h"
#include "IO/PhantomFiles.h"
#include "Scene/vtkTubularParameterNode.h"
#include "Scene/vtkTubularShapeModelNode.h"
#include "Shape/ShapeModel.h"
#include "TubularSSMTestSupport.h"
#include "vtkTubularSSMAnalysisLogic.h"
#include "vtkTubularSSMLogic.h"

#include "IO/ImageConversion.h"
#include "IO/ImageIO.h"
#include "IO/ShapeModelFolder.h"
#include "Mesh/Decimation.h"
#include "Mesh/MeshConnectivity.h"
#include "Mesh/MeshGeometry.h"
#include "Mesh/MeshTopology.h"
#include "Mesh/TriangleTree.h"
#include "SSMPreparation.h"
#include "Segmentation/SegmentationPipeline.h"

#include <vtkImageData.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkPointData.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>

using namespace tubular;
using namespace tubular::test;
namespace fs = std::filesystem;

namespace
{

vtkSmartPointer<vtkTubularParameterNode>
settings(std::initializer_list<std::pair<const char*, const char*>> values)
{
  auto p = vtkSmartPointer<vtkTubularParameterNode>::New();
  vtkNew<vtkTubularSSMLogic> logic;
  logic->SetDefaultParameters(p);
  p->SetParameter(vtkTubularSSMLogic::ThreadsParameter, "2");
  for (const auto& [name, value] : values)
  {
    p->SetParameter(name, value);
  }
  return p;
}

Eigen::Matrix3d randomRotation(Random& random)
{
  Eigen::Quaterniond q(random.uniform(-1, 1), random.uniform(-1, 1), random.uniform(-1, 1),
                       random.uniform(-1, 1));
  return q.normalized().toRotationMatrix();
}

nlohmann::json readJson(const std::string& path)
{
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

std::string fileText(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

} // namespace

TEST(TubularSSMPipeline, RigidStageRecoversPosesOfCopiesAndAMirroredOne)
{
  // 20 copies of one bent, tapered elliptic tube under random rotations (flips about each axis
  // among them), translations up to 20 mm and renumbered vertices, and one mirrored copy marked L.
  const std::string in = freshFolder("poses-in"), out = freshFolder("poses-out") + "/model";
  const TriangleMesh base = taperedEllipticTube();
  const double length = 80.0;
  Random random(31);
  std::string table = "id,side\n";
  for (int i = 0; i < 21; ++i)
  {
    Eigen::Matrix3d R = randomRotation(random);
    if (i < 3)
    {
      R = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::Unit(i)).toRotationMatrix(); // axis flips
    }
    const Eigen::Vector3d t(random.uniform(-20, 20), random.uniform(-20, 20),
                            random.uniform(-20, 20));
    TriangleMesh copy = movedAndRenumbered(base, R, t, 100 + i);
    const std::string id = "copy-" + std::to_string(100 + i);
    if (i == 20)
    {
      copy = mirroredMesh(copy);
    }
    table += id + (i == 20 ? ",L\n" : ",R\n");
    writeSurface(toPolyData(copy), in + "/" + id + (i % 2 ? ".vtk" : ".vtp"));
  }
  writeText(in + "/subjects.csv", table);
  vtkNew<vtkTubularSSMLogic> logic;
  auto p = settings({{vtkTubularSSMLogic::LevelsParameter, "0"}});
  ASSERT_TRUE(logic->BuildModel(in.c_str(), "", p, out.c_str())) << logic->GetErrorMessage();
  EXPECT_EQ(logic->GetNumberOfModelledSubjects(), 21);
  EXPECT_EQ(logic->GetNumberOfSkippedSubjects(), 0);
  const Corresponded first = readCorresponded(out + "/stages/rigid/copy-100.vtp");
  double worst = 0.0;
  for (int i = 1; i < 21; ++i)
  {
    const Corresponded c =
        readCorresponded(out + "/stages/rigid/copy-" + std::to_string(100 + i) + ".vtp");
    ASSERT_EQ(c.points.rows(), first.points.rows());
    worst = std::max(worst, (c.points - first.points).rowwise().norm().maxCoeff());
  }
  std::cout << "largest landmark distance after the rigid stage: " << worst << " mm\n";
  EXPECT_LT(worst, 1e-3 * length) << "largest landmark distance after the rigid stage, mm";
  // The corresponded subjects lie on their own input surfaces (they sample the meshes), which
  // are moved copies: in input coordinates no two subjects' landmarks coincide, and a left
  // subject's grid faces outward like a right one's.
  for (int i = 0; i < 21; ++i)
  {
    const std::string id = "copy-" + std::to_string(100 + i);
    const Corresponded c = readCorresponded(out + "/corresponded/" + id + ".vtp");
    const TriangleMesh surface =
        toTriangleMesh(readSurface(in + "/" + id + (i % 2 ? ".vtk" : ".vtp")));
    const TriangleTree tree(surface.V, surface.F);
    double off = 0.0;
    for (Eigen::Index k = 0; k < c.input.rows(); ++k)
    {
      off = std::max(off, tree.closestPoint(c.input.row(k).transpose()).distance);
    }
    EXPECT_LT(off, 1e-6) << id << ": a landmark lies this far off its own input surface, mm";
    if (i > 0)
    {
      EXPECT_GT((c.input - first.input).rowwise().norm().mean(), 5.0) << id;
    }
    const TriangleMesh grid = toTriangleMesh(readSurface(out + "/corresponded/" + id + ".vtp"));
    const MeshConnectivity connectivity = buildConnectivity(grid);
    EXPECT_GT(cappedSignedVolume(grid, boundaryLoops(grid, connectivity)), 0.0)
        << id << ": its grid faces inward";
  }
}

TEST(TubularSSMPipeline, ClavicleLabelMapsCacheDeterminismAndLeftRight)
{
  // Five clavicle-like label maps (R, L mixed) and a mirrored copy of the first, marked L.
  const std::string in = freshFolder("clavicles-in");
  const auto subjects = writeClaviclePopulation(in, 5, 1.0);
  {
    vtkNew<vtkMatrix4x4> ijkToRas;
    vtkSmartPointer<vtkImageData> image = readImage(in + "/clavicle-01.nrrd", ijkToRas);
    // Mirror across the sagittal plane: x -> -x of every voxel centre.
    vtkNew<vtkMatrix4x4> mirrored;
    mirrored->DeepCopy(ijkToRas);
    for (int c = 0; c < 4; ++c)
    {
      mirrored->SetElement(0, c, -ijkToRas->GetElement(0, c));
    }
    writeImage(image, mirrored, in + "/clavicle-01-mirror.nrrd");
  }
  std::string table = fileText(in + "/subjects.csv") + "clavicle-01-mirror,L,female,1\n";
  writeText(in + "/subjects.csv", table);
  const std::string out = freshFolder("clavicles-out") + "/model";
  vtkNew<vtkTubularSSMLogic> logic;
  auto p = settings({{vtkTubularSSMLogic::LevelsParameter, "2"},
                     {vtkTubularSSMLogic::MaxIterationsParameter, "150"}});
  vtkNew<vtkTubularShapeModelNode> model;
  ASSERT_TRUE(logic->BuildModel(in.c_str(), nullptr, p, out.c_str(), model))
      << logic->GetErrorMessage();
  EXPECT_EQ(logic->GetNumberOfModelledSubjects(), 6);
  EXPECT_EQ(logic->GetNumberOfCachedSubjects(), 0);
  ASSERT_NE(model->GetPolyData(), nullptr);
  EXPECT_NE(model->GetPolyData()->GetPointData()->GetArray("Mode1"), nullptr);
  // Left/right: the mirrored copy lands on the right subject's correspondence.
  const Corresponded right = readCorresponded(out + "/corresponded/clavicle-01.vtp");
  const Corresponded left = readCorresponded(out + "/corresponded/clavicle-01-mirror.vtp");
  const double meanDistance = (right.points - left.points).rowwise().norm().mean();
  std::cout << "mirrored copy to its right subject: " << meanDistance << " mm\n";
  EXPECT_LE(meanDistance, 0.1) << "mm";
  // ... while in their input coordinates they are each other's mirror images.
  Eigen::Matrix<double, Eigen::Dynamic, 3> back = left.input;
  back.col(0) = -back.col(0);
  EXPECT_LE((back - right.input).rowwise().norm().mean(), 0.1);
  // The cache: adding one subject prepares only that one.
  const std::string modelBefore = fileText(out + "/model.vtp"),
                    scoresBefore = fileText(out + "/scores.csv");
  fs::copy_file(in + "/clavicle-02.nrrd", in + "/clavicle-07.nrrd");
  writeText(in + "/subjects.csv", table + "clavicle-07,R,female,7\n");
  ASSERT_TRUE(logic->BuildModel(in.c_str(), nullptr, p, out.c_str())) << logic->GetErrorMessage();
  EXPECT_EQ(logic->GetNumberOfModelledSubjects(), 7);
  EXPECT_EQ(logic->GetNumberOfCachedSubjects(), 6);
  const nlohmann::json summary = readJson(out + "/summary.json");
  EXPECT_FALSE(summary["subjects"]["clavicle-07"]["fromCache"].get<bool>());
  EXPECT_TRUE(summary["subjects"]["clavicle-03"]["fromCache"].get<bool>());
  fs::remove(in + "/clavicle-07.nrrd");
  writeText(in + "/subjects.csv", table);
  // Determinism: the same model bit for bit with one thread and with two, from a fresh folder.
  const std::string single = freshFolder("clavicles-single") + "/model";
  auto p1 = settings({{vtkTubularSSMLogic::LevelsParameter, "2"},
                      {vtkTubularSSMLogic::MaxIterationsParameter, "150"},
                      {vtkTubularSSMLogic::ThreadsParameter, "1"}});
  ASSERT_TRUE(logic->BuildModel(in.c_str(), nullptr, p1, single.c_str()))
      << logic->GetErrorMessage();
  EXPECT_TRUE(fileText(single + "/model.vtp") == modelBefore)
      << "model.vtp differs between 1 and 2 threads";
  EXPECT_TRUE(fileText(single + "/scores.csv") == scoresBefore);

  // A new subject fitted without its side: the mirrored copy is told to be a left bone, the
  // original a right one; as the wrong side the model describes each worse.
  vtkNew<vtkTubularSSMAnalysisLogic> fitter;
  const std::string fits = freshFolder("clavicles-fits");
  ASSERT_TRUE(fitter->FitSubject(out.c_str(), (in + "/clavicle-01-mirror.nrrd").c_str(), "",
                                 (fits + "/auto-left").c_str()))
      << fitter->GetErrorMessage();
  std::cout << fitter->GetReport();
  EXPECT_STREQ(fitter->GetFittedSide(), "L");
  EXPECT_NE(std::string(fitter->GetReport()).find("fitted as a left bone (no side given"),
            std::string::npos);
  const nlohmann::json autoLeft = readJson(fits + "/auto-left/fit.json");
  ASSERT_EQ(autoLeft["sides"].size(), 2u);
  EXPECT_EQ(autoLeft["side"], "L");
  EXPECT_FALSE(autoLeft["sideGiven"].get<bool>());
  const double leftResidual = fitter->GetResidualMean();
  ASSERT_TRUE(fitter->FitSubject(out.c_str(), (in + "/clavicle-01-mirror.nrrd").c_str(), "R",
                                 (fits + "/as-right").c_str()))
      << fitter->GetErrorMessage();
  const nlohmann::json asRight = readJson(fits + "/as-right/fit.json");
  EXPECT_EQ(asRight["sides"].size(), 1u);
  EXPECT_GT(asRight["descriptionLength"].get<double>(),
            autoLeft["descriptionLength"].get<double>());
  EXPECT_GT(fitter->GetResidualMean(), leftResidual);
  ASSERT_TRUE(fitter->FitSubject(out.c_str(), (in + "/clavicle-01.nrrd").c_str(), "",
                                 (fits + "/auto-right").c_str()))
      << fitter->GetErrorMessage();
  EXPECT_STREQ(fitter->GetFittedSide(), "R");
  // fit.vtp lies on the subject as it was given (the left bone unmirrored) with the matrix to
  // the model frame: its landmarks are near the model's own correspondence of that subject.
  const Corresponded fitted = readCorresponded(fits + "/auto-left/fit.vtp");
  vtkSmartPointer<vtkPolyData> fitFile = readSurface(fits + "/auto-left/fit.vtp");
  vtkDataArray* modelFrame = fitFile->GetPointData()->GetArray("ModelFramePosition");
  ASSERT_NE(modelFrame, nullptr);
  double worst = 0.0;
  for (Eigen::Index k = 0; k < fitted.points.rows(); ++k)
  {
    const Eigen::Vector3d q(modelFrame->GetTuple3(k));
    worst = std::max(worst, (q - fitted.points.row(k).transpose()).norm());
  }
  EXPECT_LT(worst, 1e-6) << "SubjectToModel does not take fit.vtp to its model-frame positions";
  const Corresponded own = readCorresponded(out + "/corresponded/clavicle-01-mirror.vtp");
  ASSERT_EQ(own.input.rows(), fitted.input.rows());
  const double onSubject = (own.input - fitted.input).rowwise().norm().mean();
  std::cout << "fit.vtp to the model's own landmarks of that subject: " << onSubject << " mm\n";
  EXPECT_LT(onSubject, 1.0);
  // In the input coordinates the left fit mirrors the right one's landmarks.
  const Corresponded rightFit = readCorresponded(fits + "/auto-right/fit.vtp");
  Eigen::Matrix<double, Eigen::Dynamic, 3> mirroredBack = fitted.input;
  mirroredBack.col(0) = -mirroredBack.col(0);
  EXPECT_LT((mirroredBack - rightFit.input).rowwise().norm().mean(), 1.0);
}

namespace
{

// lambda_3 / sum(lambda) of the subjects of one stage folder, in the model frame.
double thirdModeShare(const std::string& folder, const std::vector<std::string>& ids)
{
  shape::LandmarkMatrix X;
  for (size_t i = 0; i < ids.size(); ++i)
  {
    const Corresponded c = readCorresponded(folder + "/" + ids[i] + ".vtp");
    if (i == 0)
    {
      X.resize(3 * c.points.rows(), ids.size());
    }
    for (Eigen::Index k = 0; k < c.points.rows(); ++k)
    {
      X.block<3, 1>(3 * k, i) = c.points.row(k).transpose();
    }
  }
  const Eigen::VectorXd lambda = shape::modeVariances(X);
  return lambda(2) / lambda.sum();
}

} // namespace

TEST(TubularSSMPipeline, TwoKnownModesComeOutAsTwoModes)
{
  // Tubes whose radius profile varies in two known ways (amplitudes 1 and 0.5 mm) with 0.05 mm
  // of noise on every vertex, moved and renumbered: through the whole pipeline the third mode
  // holds at most 2 % of the variance. The control: matching the same tubes by relative length
  // alone (the same fraction of each meridian's arc length) spreads the variation over more modes.
  const std::string in = freshFolder("modes-in");
  Random random(5);
  std::vector<std::string> ids;
  shape::LandmarkMatrix byLength;
  const int controlAround = 24, controlAlong = 80;
  for (int i = 0; i < 12; ++i)
  {
    const double b1 = random.uniform(-1.7, 1.7), b2 = random.uniform(-1.7, 1.7);
    phantoms::SweepSpec spec;
    spec.around = 48;
    spec.along = 60;
    spec.centre = [](double s) { return Eigen::Vector3d(6.0 * std::sin(M_PI * s), 0.0, 80.0 * s); };
    spec.radius = [b1, b2](double, double s)
    {
      return 5.0 + b1 * 1.0 * std::exp(-std::pow((s - 0.3) / 0.035, 2)) +
             b2 * 0.5 * std::exp(-std::pow((s - 0.7) / 0.035, 2));
    };
    // The control's landmarks: at fractions of each meridian's arc length.
    const auto frames = phantoms::sweepFrames(spec);
    if (i == 0)
    {
      byLength.resize(3 * controlAround * controlAlong, 12);
    }
    for (int a = 0; a < controlAround; ++a)
    {
      const double theta = 2.0 * M_PI * a / controlAround;
      const int n = 2000;
      std::vector<double> arc(n + 1, 0.0);
      for (int m = 1; m <= n; ++m)
      {
        arc[m] = arc[m - 1] + (phantoms::sweepPoint(spec, frames, theta, double(m) / n) -
                               phantoms::sweepPoint(spec, frames, theta, double(m - 1) / n))
                                  .norm();
      }
      for (int j = 0; j < controlAlong; ++j)
      {
        const double target = arc[n] * j / (controlAlong - 1);
        const size_t m = std::clamp<size_t>(
            std::lower_bound(arc.begin(), arc.end(), target) - arc.begin(), 1, n);
        const double s = (m - 1 + (target - arc[m - 1]) / std::max(1e-12, arc[m] - arc[m - 1])) / n;
        byLength.block<3, 1>(3 * (j * controlAround + a), i) =
            phantoms::sweepPoint(spec, frames, theta, s);
      }
    }
    TriangleMesh mesh = phantoms::sweepTube(spec);
    for (int v = 0; v < mesh.vertexCount(); ++v)
    {
      const Eigen::Vector3d x = mesh.V.row(v);
      const Eigen::Vector3d radial =
          Eigen::Vector3d(x(0) - 6.0 * std::sin(M_PI * x(2) / 80.0), x(1), 0.0).normalized();
      mesh.V.row(v) += 0.05 * random.uniform(-1.7, 1.7) * radial.transpose();
    }
    Eigen::Matrix3d R = randomRotation(random);
    ids.push_back("tube-" + std::to_string(10 + i));
    writeSurface(
        toPolyData(movedAndRenumbered(mesh, R, Eigen::Vector3d(random.uniform(-9, 9), 0, 0), i)),
        in + "/" + ids.back() + ".vtp");
  }
  const Eigen::VectorXd control = shape::modeVariances(byLength);
  const double controlShare = control(2) / control.sum();
  const std::string out = freshFolder("modes-out") + "/model";
  vtkNew<vtkTubularSSMLogic> logic;
  auto p = settings({{vtkTubularSSMLogic::MaxIterationsParameter, "250"}});
  ASSERT_TRUE(logic->BuildModel(in.c_str(), "", p, out.c_str())) << logic->GetErrorMessage();
  const double rigid = thirdModeShare(out + "/stages/rigid", ids);
  const double final = thirdModeShare(out + "/corresponded", ids);
  std::cout << "lambda3 / sum: by relative length " << controlShare << ", rigid stage " << rigid
            << ", final " << final << "\n"
            << logic->GetReport();
  EXPECT_GT(controlShare, 0.02);
  EXPECT_LE(final, 0.02);
}

TEST(TubularSSMPipeline, UnusableSubjectsAreSkippedAndNamed)
{
  const std::string in = freshFolder("skips-in");
  const TriangleMesh base = taperedEllipticTube(24, 24);
  for (int i = 0; i < 3; ++i)
  {
    Eigen::Matrix3d R = Eigen::AngleAxisd(0.3 * i, Eigen::Vector3d::UnitY()).toRotationMatrix();
    writeSurface(toPolyData(movedAndRenumbered(base, R, Eigen::Vector3d(i, 0, 0), i)),
                 in + "/tube-" + std::to_string(i) + ".vtk");
  }
  writeText(in + "/broken.stl", "solid broken\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n");
  // Two tubes in one file: not a tube.
  TriangleMesh two = base;
  TriangleMesh shifted = base;
  shifted.V.col(0).array() += 50.0;
  two.V.resize(base.vertexCount() * 2, 3);
  two.V << base.V, shifted.V;
  two.F.resize(base.faceCount() * 2, 3);
  two.F << base.F, (base.F.array() + base.vertexCount()).matrix();
  writeSurface(toPolyData(two), in + "/two-tubes.vtp");
  writeText(in + "/notes.txt", "not a subject\n");
  const std::string out = freshFolder("skips-out") + "/model";
  vtkNew<vtkTubularSSMLogic> logic;
  auto p = settings({{vtkTubularSSMLogic::LevelsParameter, "1"},
                     {vtkTubularSSMLogic::MaxIterationsParameter, "50"}});
  ASSERT_TRUE(logic->BuildModel(in.c_str(), "", p, out.c_str())) << logic->GetErrorMessage();
  EXPECT_EQ(logic->GetNumberOfModelledSubjects(), 3);
  EXPECT_EQ(logic->GetNumberOfSkippedSubjects(), 2);
  const std::string skipped = logic->GetSkippedSubjects();
  EXPECT_NE(skipped.find("broken:"), std::string::npos) << skipped;
  EXPECT_NE(skipped.find("two-tubes:"), std::string::npos) << skipped;
  const nlohmann::json summary = readJson(out + "/summary.json");
  EXPECT_EQ(summary["skipped"].size(), 2u);
  EXPECT_EQ(summary["ignoredFiles"][0], "notes.txt");
  EXPECT_TRUE(fs::exists(out + "/model.vtp"));
}

TEST(TubularSSMPipeline, RefusesWhatItCannotModelAndWritesNothing)
{
  vtkNew<vtkTubularSSMLogic> logic;
  auto p = settings({{vtkTubularSSMLogic::LevelsParameter, "1"}});
  // Fewer than three subjects: refused before any work, nothing written.
  const std::string in = freshFolder("few-in");
  const TriangleMesh base = taperedEllipticTube(24, 24);
  writeSurface(toPolyData(base), in + "/a.vtk");
  writeSurface(toPolyData(base), in + "/b.vtk");
  const std::string out = freshFolder("few-out") + "/model";
  EXPECT_FALSE(logic->BuildModel(in.c_str(), "", p, out.c_str()));
  EXPECT_NE(std::string(logic->GetErrorMessage())
                .find("holds 2 subjects (a, b); a shape model needs at least 3 usable subjects"),
            std::string::npos)
      << logic->GetErrorMessage();
  EXPECT_FALSE(fs::exists(out));
  // Fewer than three usable subjects (one of three cannot be read): an error after the
  // preparation, no model, the prepared subjects' cache stays for the next run.
  writeText(in + "/broken.vtk", "# vtk DataFile Version 3.0\nbroken\nASCII\n");
  EXPECT_FALSE(logic->BuildModel(in.c_str(), "", p, out.c_str()));
  EXPECT_NE(std::string(logic->GetErrorMessage()).find("at least 3 usable subjects"),
            std::string::npos)
      << logic->GetErrorMessage();
  EXPECT_FALSE(fs::exists(out + "/model.vtp"));
  EXPECT_TRUE(fs::exists(out + "/cache/a.vtp"));
  fs::remove(in + "/broken.vtk");
  // A folder of other files is refused and left as it was.
  const std::string other = freshFolder("other");
  writeText(other + "/thesis.tex", "mine\n");
  writeSurface(toPolyData(base), in + "/c.vtk");
  EXPECT_FALSE(logic->BuildModel(in.c_str(), "", p, other.c_str()));
  EXPECT_NE(std::string(logic->GetErrorMessage()).find("did not write"), std::string::npos)
      << logic->GetErrorMessage();
  EXPECT_EQ(fs::directory_iterator(other)->path().filename(), "thesis.tex");
  EXPECT_EQ(std::distance(fs::directory_iterator(other), fs::directory_iterator()), 1);
  // A table it cannot read: named with its line and column.
  writeText(in + "/subjects.csv", "id,side\na,X\n");
  EXPECT_FALSE(logic->BuildModel(in.c_str(), "", p, out.c_str()));
  EXPECT_NE(std::string(logic->GetErrorMessage()).find("line 2, column side"), std::string::npos)
      << logic->GetErrorMessage();
  fs::remove(in + "/subjects.csv");
  // A label map without the asked label is skipped with that reason.
  const std::string labels = freshFolder("labels-in");
  writeClaviclePopulation(labels, 3, 1.5);
  auto p5 = settings(
      {{vtkTubularSSMLogic::LevelsParameter, "1"}, {vtkTubularSSMLogic::LabelParameter, "5"}});
  EXPECT_FALSE(
      logic->BuildModel(labels.c_str(), "", p5, (freshFolder("labels-out") + "/m").c_str()));
  EXPECT_NE(std::string(logic->GetErrorMessage()).find("no voxel with label 5"), std::string::npos)
      << logic->GetErrorMessage();
  // Settings out of range.
  auto bad = settings({{vtkTubularSSMLogic::CutoffParameter, "-1"}});
  EXPECT_FALSE(logic->BuildModel(in.c_str(), "", bad, out.c_str()));
  EXPECT_NE(std::string(logic->GetErrorMessage()).find("Cutoff"), std::string::npos)
      << logic->GetErrorMessage();
}

TEST(TubularSSMPipeline, AClosedSurfaceWithAHandleIsRepairedAndReportedThenOpened)
{
  // A rod of radius 6 mm and length 60 mm at 0.5 mm voxels with a 0.5 mm tunnel drilled
  // straight through it: its surface, extracted without closing, is closed and of genus 1.
  const double voxel = 0.5;
  const int nx = 34, ny = 34, nz = 136;
  vtkNew<vtkImageData> image;
  image->SetDimensions(nx, ny, nz);
  image->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  auto* values = static_cast<unsigned char*>(image->GetScalarPointer());
  for (int k = 0; k < nz; ++k)
  {
    for (int j = 0; j < ny; ++j)
    {
      for (int i = 0; i < nx; ++i)
      {
        const double x = (i - 0.5 * (nx - 1)) * voxel, y = (j - 0.5 * (ny - 1)) * voxel,
                     z = k * voxel;
        const bool rod = std::hypot(x, y) <= 6.0 && z >= 4.0 && z <= 64.0;
        const bool tunnel = k == nz / 2 && j == ny / 2; // along x through the axis
        values[(static_cast<size_t>(k) * ny + j) * nx + i] = rod && !tunnel ? 1 : 0;
      }
    }
  }
  vtkNew<vtkMatrix4x4> ijkToRas;
  for (int d = 0; d < 3; ++d)
  {
    ijkToRas->SetElement(d, d, voxel);
  }
  const SegmentationResult segmented = segmentImage(image, ijkToRas, labelMapSettings({1}));
  const TriangleMesh withHandle = toTriangleMesh(segmented.surface);
  const TopologyReport before = analyzeTopology(withHandle);
  ASSERT_TRUE(before.isClosed());
  ASSERT_EQ(before.genus, 1) << "the phantom must have its handle";
  const std::string in = freshFolder("handle-in");
  writeSurface(segmented.surface, in + "/rod.vtp");

  ssm::SubjectRecord subject;
  subject.id = "rod";
  subject.path = in + "/rod.vtp";
  const ssm::PreparedSubject prepared = ssm::prepareSubject(subject, {}, "");
  ASSERT_TRUE(prepared.ok) << prepared.problem;
  EXPECT_EQ(prepared.report.value("repairReason", ""), "genus 1");
  ASSERT_TRUE(prepared.report.contains("repair"));
  const double mean = prepared.report["repair"]["meanDistance"].get<double>();
  const double largest = prepared.report["repair"]["maxDistance"].get<double>();
  std::cout << "repair: mean " << mean << " mm, largest " << largest << " mm\n";
  EXPECT_LT(mean, 0.3);
  EXPECT_LT(largest, 1.0); // the filled tunnel lies within its own radius of the input
  // The repaired surface was opened into a tube and mapped without flips.
  const TopologyReport tube = analyzeTopology(prepared.mesh);
  EXPECT_EQ(tube.boundaryLoopSizes.size(), 2u);
  EXPECT_EQ(tube.genus, 0);
  EXPECT_EQ(prepared.report["flippedTriangles"].get<int>(), 0);

  // A coarser input (a quarter of the triangles, the handle kept) repaired at 0.3 mm voxels:
  // the extraction makes many times the input's vertices, and the repaired surface comes back
  // at the input's resolution, still close to it and still a tube once opened.
  const TriangleMesh coarse = decimateMesh(withHandle, withHandle.faceCount() / 4);
  ASSERT_EQ(analyzeTopology(coarse).genus, 1);
  writeSurface(toPolyData(coarse), in + "/coarse-rod.vtp");
  subject.id = "coarse-rod";
  subject.path = in + "/coarse-rod.vtp";
  ssm::PreparationSettings fine;
  fine.repairResolution = 0.3;
  const ssm::PreparedSubject decimated = ssm::prepareSubject(subject, fine, "");
  ASSERT_TRUE(decimated.ok) << decimated.problem;
  const nlohmann::json& repair = decimated.report["repair"];
  std::cout << "coarse input " << coarse.vertexCount() << " vertices, extracted "
            << repair["verticesExtracted"] << ", repaired " << repair["vertices"]
            << "; prepared in " << decimated.report["seconds"] << " s\n";
  EXPECT_GT(repair["verticesExtracted"].get<int>(), 4 * coarse.vertexCount());
  EXPECT_LE(repair["vertices"].get<int>(), coarse.vertexCount() + 2);
  EXPECT_LT(repair["meanDistance"].get<double>(), 0.3);
  EXPECT_EQ(analyzeTopology(decimated.mesh).genus, 0);
  EXPECT_EQ(decimated.report["flippedTriangles"].get<int>(), 0);
}

TEST(TubularSSMPipeline, WhatTheOpeningsTookIsMeasuredOnACapsule)
{
  // A capsule: a cylinder of radius 10 mm and length 60 mm closed by hemispheres of 20 rings
  // (4.5 degrees apart). An opening of geodesic radius 6 mm (along edges: ring k lies k chords
  // of 2 R sin(2.25 deg) = 0.785 mm from the pole) removes rings 0-7, so the first ring kept
  // lies at 36 degrees: the cap taken is R (1 - cos 36 deg) = 1.910 mm deep and about
  // 2 pi R^2 (1 - cos 36 deg) = 120.0 mm^2 of the sphere.
  const double R = 10.0, half = 30.0;
  const int around = 48, capRings = 20;
  std::vector<Eigen::Vector3d> points;
  std::vector<std::array<int, 3>> faces;
  points.emplace_back(0.0, 0.0, -half - R); // bottom pole
  std::vector<double> z, r;
  for (int k = 1; k <= capRings; ++k) // bottom hemisphere, pole to equator
  {
    const double t = k * M_PI / 2.0 / capRings;
    z.push_back(-half - R * std::cos(t));
    r.push_back(R * std::sin(t));
  }
  for (int k = 1; k < 12; ++k) // the cylinder
  {
    z.push_back(-half + 2.0 * half * k / 12.0);
    r.push_back(R);
  }
  for (int k = capRings; k >= 1; --k) // top hemisphere, equator to pole
  {
    const double t = k * M_PI / 2.0 / capRings;
    z.push_back(half + R * std::cos(t));
    r.push_back(R * std::sin(t));
  }
  for (std::size_t ring = 0; ring < z.size(); ++ring)
  {
    for (int i = 0; i < around; ++i)
    {
      const double a = 2.0 * M_PI * i / around;
      points.emplace_back(r[ring] * std::cos(a), r[ring] * std::sin(a), z[ring]);
    }
  }
  const int top = static_cast<int>(points.size());
  points.emplace_back(0.0, 0.0, half + R);
  const auto at = [&](std::size_t ring, int i)
  { return 1 + static_cast<int>(ring) * around + (i % around); };
  for (int i = 0; i < around; ++i)
  {
    faces.push_back({0, at(0, i + 1), at(0, i)});
    for (std::size_t ring = 0; ring + 1 < z.size(); ++ring)
    {
      faces.push_back({at(ring, i), at(ring, i + 1), at(ring + 1, i + 1)});
      faces.push_back({at(ring, i), at(ring + 1, i + 1), at(ring + 1, i)});
    }
    faces.push_back({top, at(z.size() - 1, i), at(z.size() - 1, i + 1)});
  }
  TriangleMesh capsule;
  capsule.V.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (std::size_t v = 0; v < points.size(); ++v)
  {
    capsule.V.row(static_cast<Eigen::Index>(v)) = points[v].transpose();
  }
  capsule.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t f = 0; f < faces.size(); ++f)
  {
    capsule.F.row(static_cast<Eigen::Index>(f)) << faces[f][0], faces[f][1], faces[f][2];
  }
  const TopologyReport t = analyzeTopology(capsule);
  ASSERT_TRUE(t.isClosed() && t.genus == 0 && t.isCleanManifold()) << t.toString();
  const std::string in = freshFolder("capsule-in");
  writeSurface(toPolyData(capsule), in + "/capsule.vtp");
  ssm::SubjectRecord subject;
  subject.id = "capsule";
  subject.path = in + "/capsule.vtp";
  ssm::PreparationSettings settings;
  settings.openingRadius = 6.0;
  const ssm::PreparedSubject prepared = ssm::prepareSubject(subject, settings, "");
  ASSERT_TRUE(prepared.ok) << prepared.problem;
  const nlohmann::json& loss = prepared.report["openingLoss"];
  ASSERT_EQ(loss.size(), 2u) << prepared.report.dump();
  const double depth = R * (1.0 - std::cos(36.0 * M_PI / 180.0));
  const double cap = 2.0 * M_PI * R * R * (1.0 - std::cos(36.0 * M_PI / 180.0));
  for (const auto& end : loss)
  {
    EXPECT_NEAR(end["depthMm"].get<double>(), depth, 0.002) << loss.dump();
    EXPECT_NEAR(end["areaMm2"].get<double>(), cap, 0.02 * cap) << loss.dump();
  }
  // The automatic opening: 1 % of the 80 mm length is 0.8 mm, so two mean edge lengths decide;
  // it takes less than a millimetre of depth.
  const ssm::PreparedSubject automatic = ssm::prepareSubject(subject, {}, "");
  ASSERT_TRUE(automatic.ok) << automatic.problem;
  for (const auto& end : automatic.report["openingLoss"])
  {
    EXPECT_LT(end["depthMm"].get<double>(), 1.0) << automatic.report.dump();
  }
}

TEST(TubularSSMPipeline, ProcrustesScalingModelsShapeWithoutSize)
{
  // Nine bent elliptic tubes, each an exact copy of its shape scaled by s_i (0.8 to 1.25),
  // whose only shape variation is the ellipticity e_i, not related to s_i. Without scaling the
  // first mode is size; with Procrustes scaling it is the ellipticity, the sizes come back in
  // the ratios of s_i, and the model's total variance is what the ellipticity alone gives.
  const std::string in = freshFolder("scaling-in");
  const double s[9] = {0.8, 1.25, 0.95, 1.1, 0.85, 1.2, 1.0, 0.9, 1.15};
  const double e[9] = {0.1, -0.05, 0.15, 0.0, -0.1, 0.05, -0.15, 0.12, -0.02};
  Random random(11);
  for (int i = 0; i < 9; ++i)
  {
    phantoms::SweepSpec spec;
    spec.around = 30;
    spec.along = 36;
    spec.centre = [](double t)
    { return Eigen::Vector3d(9.0 * std::sin(M_PI * t) + 4.0 * t * t, 6.0 * t * t * t, 80.0 * t); };
    const double ei = e[i];
    spec.radius = [ei](double theta, double t)
    {
      const double a = 7.0 * (1.0 + ei) * (1.0 + 0.3 * t), b = 7.0 * (1.0 - ei) * (1.0 + 0.1 * t);
      return a * b / std::hypot(b * std::cos(theta), a * std::sin(theta));
    };
    TriangleMesh tube = phantoms::sweepTube(spec);
    tube.V *= s[i];
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(random.uniform(-0.4, 0.4), Eigen::Vector3d::UnitY()).toRotationMatrix();
    writeSurface(toPolyData(movedAndRenumbered(tube, R, Eigen::Vector3d(5.0 * i, 0, 0), i)),
                 in + "/tube-" + std::to_string(i) + ".vtp");
  }
  vtkNew<vtkTubularSSMLogic> logic;
  const auto build = [&](const char* scaling, const std::string& out)
  {
    auto p = settings({{vtkTubularSSMLogic::LevelsParameter, "1"},
                       {vtkTubularSSMLogic::MaxIterationsParameter, "150"},
                       {vtkTubularSSMLogic::ScalingParameter, scaling}});
    EXPECT_TRUE(logic->BuildModel(in.c_str(), "", p, out.c_str())) << logic->GetErrorMessage();
    return readJson(out + "/summary.json");
  };
  const std::string plain = freshFolder("scaling-plain") + "/model",
                    scaled = freshFolder("scaling-scaled") + "/model";
  const nlohmann::json withSize = build("false", plain);
  const nlohmann::json withoutSize = build("true", scaled);
  EXPECT_FALSE(withSize["scaling"]["procrustes"].get<bool>());
  EXPECT_TRUE(withoutSize["scaling"]["procrustes"].get<bool>());
  // The sizes in the ratios of the scale factors (tube-0 has s = 0.8).
  const auto size = [&](int i)
  { return withoutSize["subjects"]["tube-" + std::to_string(i)]["centroidSizeMm"].get<double>(); };
  for (int i = 1; i < 9; ++i)
  {
    EXPECT_NEAR(size(i) / size(0), s[i] / s[0], 0.01 * s[i] / s[0]) << "tube-" << i;
    const double scale =
        withoutSize["subjects"]["tube-" + std::to_string(i)]["scale"].get<double>();
    EXPECT_NEAR(scale * size(i), withoutSize["scaling"]["meanCentroidSizeMm"].get<double>(), 1e-9);
  }
  // The first mode's coefficients against s (without scaling) and e (with it).
  const auto correlation = [](const std::vector<double>& a, const double* b)
  {
    double ma = 0, mb = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
    {
      ma += a[i] / a.size();
      mb += b[i] / a.size();
    }
    double sab = 0, saa = 0, sbb = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
    {
      sab += (a[i] - ma) * (b[i] - mb);
      saa += (a[i] - ma) * (a[i] - ma);
      sbb += (b[i] - mb) * (b[i] - mb);
    }
    return sab / std::sqrt(saa * sbb);
  };
  const auto firstMode = [&](const std::string& model)
  {
    const ShapeModelFolder folder = readShapeModelFolder(model, false);
    std::vector<double> b(9);
    for (int i = 0; i < 9; ++i)
    {
      const auto it = std::find(folder.ids.begin(), folder.ids.end(), "tube-" + std::to_string(i));
      b[i] = folder.coefficients(it - folder.ids.begin(), 0);
    }
    return b;
  };
  const double sizeFirst = std::abs(correlation(firstMode(plain), s));
  const double shapeFirst = std::abs(correlation(firstMode(scaled), e));
  std::cout << "mode 1 against size without scaling: |r| = " << sizeFirst
            << "; against ellipticity with scaling: |r| = " << shapeFirst << "\n";
  EXPECT_GT(sizeFirst, 0.95);
  EXPECT_GT(shapeFirst, 0.95);
  const auto total = [](const nlohmann::json& j)
  {
    double sum = 0.0;
    for (const auto& v : j["variances"])
    {
      sum += v.get<double>();
    }
    return sum;
  };
  EXPECT_LT(total(withoutSize), 0.25 * total(withSize));
  // The analysis of the scaled model says it is of shape alone.
  vtkNew<vtkTubularSSMAnalysisLogic> analysis;
  auto q = vtkSmartPointer<vtkTubularParameterNode>::New();
  analysis->SetDefaultParameters(q);
  q->SetParameter(vtkTubularSSMAnalysisLogic::PicturesParameter, "false");
  q->SetParameter(vtkTubularSSMAnalysisLogic::SamplesParameter, "20");
  const std::string report = freshFolder("scaling-report") + "/report";
  ASSERT_TRUE(analysis->Analyze(scaled.c_str(), "", q, report.c_str()))
      << analysis->GetErrorMessage();
  EXPECT_NE(std::string(analysis->GetReport()).find("shape without size"), std::string::npos);
  EXPECT_NE(fileText(report + "/index.html").find("Shape without size."), std::string::npos);
}
