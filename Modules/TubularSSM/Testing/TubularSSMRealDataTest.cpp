// TubularSSM on two real femurs (../shared/data/real, statismo's femur meshes); skipped when the
// files are absent.

#include "Mesh/Decimation.h"
#include "Mesh/MeshTopology.h"
#include "Mesh/TriangleTree.h"
#include "SSMPreparation.h"
#include "Scene/vtkTubularParameterNode.h"
#include "Shape/ShapeModel.h"
#include "TubularSSMTestSupport.h"
#include "vtkTubularSSMLogic.h"

#include <vtkNew.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>

using namespace tubular;
using namespace tubular::test;
namespace fs = std::filesystem;

namespace
{

std::string femur(const std::string& id)
{
  return std::string(TUBULAR_REAL_DATA_DIR) + "/femur-" + id + ".vtk";
}

#define REQUIRE_FEMURS()                                                                           \
  if (!fs::exists(femur("VSD001")) || !fs::exists(femur("VSD002")))                                \
  {                                                                                                \
    GTEST_SKIP() << "real data set absent: " << femur("VSD001");                                   \
  }

// The subject's input surface in the model frame (the matrix of its corresponded file).
TriangleMesh inModelFrame(const TriangleMesh& input, const Corresponded& c)
{
  // Fit the affine map input -> points from the landmarks (exact for the rigid pose).
  const Eigen::Index n = c.input.rows();
  Eigen::MatrixXd A(n, 4);
  A << c.input, Eigen::VectorXd::Ones(n);
  const Eigen::MatrixXd M = A.colPivHouseholderQr().solve(c.points); // 4 x 3
  TriangleMesh out = input;
  out.V = (Eigen::MatrixXd(input.V.rows(), 4) << input.V, Eigen::VectorXd::Ones(input.V.rows()))
              .finished() *
          M;
  return out;
}

// Leave-one-out generalization with one mode: each subject reconstructed from the model of
// the others, as the area-free mean distance of the reconstruction's landmarks to the
// subject's own surface (mm), averaged over the subjects.
double leaveOneOut(const std::vector<Corresponded>& subjects,
                   const std::vector<TriangleMesh>& surfaces)
{
  const int ns = static_cast<int>(subjects.size());
  const Eigen::Index np = subjects[0].points.rows();
  double total = 0.0;
  for (int out = 0; out < ns; ++out)
  {
    Eigen::MatrixXd X(3 * np, ns - 1);
    for (int i = 0, col = 0; i < ns; ++i)
    {
      if (i == out)
      {
        continue;
      }
      const Eigen::MatrixXd P = subjects[i].points.transpose();
      X.col(col++) = Eigen::Map<const Eigen::VectorXd>(P.data(), 3 * np);
    }
    const Eigen::VectorXd mean = X.rowwise().mean();
    const Eigen::MatrixXd centred = X.colwise() - mean;
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(centred, Eigen::ComputeThinU);
    const Eigen::VectorXd mode = svd.matrixU().col(0);
    const Eigen::MatrixXd P = subjects[out].points.transpose();
    const Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(P.data(), 3 * np);
    const Eigen::VectorXd reconstruction = mean + mode * mode.dot(x - mean);
    const TriangleMesh surface = inModelFrame(surfaces[out], subjects[out]);
    const TriangleTree tree(surface.V, surface.F);
    double sum = 0.0;
    for (Eigen::Index k = 0; k < np; ++k)
    {
      sum += tree.closestPoint(reconstruction.segment<3>(3 * k)).distance;
    }
    total += sum / np;
  }
  return total / ns;
}

} // namespace

TEST(TubularSSMRealData, FemursArePreparedAsTubesWithoutFlips)
{
  REQUIRE_FEMURS();
  for (const std::string id : {"VSD001", "VSD002"})
  {
    ssm::SubjectRecord subject;
    subject.id = id;
    subject.path = femur(id);
    const ssm::PreparedSubject prepared = ssm::prepareSubject(subject, {}, "", 2);
    ASSERT_TRUE(prepared.ok) << prepared.problem;
    const TopologyReport tube = analyzeTopology(prepared.mesh);
    EXPECT_EQ(tube.boundaryLoopSizes.size(), 2u) << id;
    EXPECT_EQ(tube.genus, 0) << id;
    EXPECT_EQ(prepared.report["flippedTriangles"].get<int>(), 0) << id;
    // VSD002 is closed and of genus 0 but has 4 zero-area triangles: it goes through the repair.
    EXPECT_EQ(prepared.report.value("repairReason", "none"),
              id == "VSD001" ? "none" : "4 degenerate triangles")
        << id;
  }
}

TEST(TubularSSMRealData, RepairOfAFemurStaysOnItsSurface)
{
  REQUIRE_FEMURS();
  const TriangleMesh bone = toTriangleMesh(readSurface(femur("VSD001")));
  nlohmann::json report;
  const TriangleMesh repaired = ssm::repairClosedSurface(bone, 0.0, report);
  const TopologyReport topology = analyzeTopology(repaired);
  EXPECT_TRUE(topology.isClosed());
  EXPECT_EQ(topology.genus, 0);
  const double mean = report["repair"]["meanDistance"].get<double>();
  std::cout << "femur repaired at " << report["repair"]["voxelSize"] << " mm: mean distance "
            << mean << " mm, largest " << report["repair"]["maxDistance"] << " mm\n";
  EXPECT_LE(mean, 0.3);
}

TEST(TubularSSMRealData, AFemurAndItsDecimatedCopyCorrespond)
{
  REQUIRE_FEMURS();
  const std::string in = freshFolder("femurs-in"), out = freshFolder("femurs-out") + "/model";
  fs::copy_file(femur("VSD001"), in + "/VSD001.vtk");
  fs::copy_file(femur("VSD002"), in + "/VSD002.vtk");
  const TriangleMesh bone = toTriangleMesh(readSurface(femur("VSD001")));
  const TriangleMesh half = decimateMesh(bone, bone.faceCount() / 2);
  writeSurface(toPolyData(half), in + "/VSD001-half.vtp");

  auto p = vtkSmartPointer<vtkTubularParameterNode>::New();
  vtkNew<vtkTubularSSMLogic> logic;
  logic->SetDefaultParameters(p);
  p->SetParameter(vtkTubularSSMLogic::ThreadsParameter, "2");
  ASSERT_TRUE(logic->BuildModel(in.c_str(), "", p, out.c_str())) << logic->GetErrorMessage();
  ASSERT_EQ(logic->GetNumberOfModelledSubjects(), 3);
  std::cout << logic->GetReport() << "\n";

  const std::vector<std::string> ids{"VSD001", "VSD001-half", "VSD002"};
  std::vector<Corresponded> rigid, final;
  std::vector<TriangleMesh> surfaces;
  for (const std::string& id : ids)
  {
    rigid.push_back(readCorresponded(out + "/stages/rigid/" + id + ".vtp"));
    final.push_back(readCorresponded(out + "/corresponded/" + id + ".vtp"));
  }
  surfaces = {bone, half, toTriangleMesh(readSurface(femur("VSD002")))};
  // The copy corresponds to its original: the same landmarks to within the decimation.
  const double copyDistance = (final[0].points - final[1].points).rowwise().norm().mean();
  std::cout << "VSD001 to its decimated copy: " << copyDistance << " mm (mean landmark distance)\n";
  EXPECT_LE(copyDistance, 1.0);
  // The optimized correspondence generalizes at least as well as the rigid one.
  const double gRigid = leaveOneOut(rigid, surfaces), gFinal = leaveOneOut(final, surfaces);
  std::cout << "leave-one-out generalization (1 mode): rigid " << gRigid << " mm, optimized "
            << gFinal << " mm\n";
  EXPECT_LE(gFinal, gRigid + 1e-9);
}

TEST(TubularSSMRealData, ARealFemurAndItsMirrorImageAsALeftOneCorrespond)
{
  // VSD001 as a right femur, its mirror image (x -> -x, as a left femur is) marked L, and VSD002:
  // the mirrored copy, mirrored back for the model, is the right one's shape: its landmarks in
  // the model frame lie within 0.1 mm of the right one's.
  REQUIRE_FEMURS();
  const std::string in = freshFolder("mirror-in"), out = freshFolder("mirror-out") + "/model";
  fs::copy_file(femur("VSD001"), in + "/VSD001.vtk");
  fs::copy_file(femur("VSD002"), in + "/VSD002.vtk");
  TriangleMesh left = toTriangleMesh(readSurface(femur("VSD001")));
  left.V.col(0) = -left.V.col(0);
  left.F.col(1).swap(left.F.col(2));
  writeSurface(toPolyData(left), in + "/VSD001-left.vtp");
  writeText(in + "/subjects.csv", "id,side\nVSD001,R\nVSD001-left,L\nVSD002,R\n");
  auto p = vtkSmartPointer<vtkTubularParameterNode>::New();
  vtkNew<vtkTubularSSMLogic> logic;
  logic->SetDefaultParameters(p);
  p->SetParameter(vtkTubularSSMLogic::ThreadsParameter, "2");
  p->SetParameter(vtkTubularSSMLogic::LevelsParameter, "2");
  ASSERT_TRUE(logic->BuildModel(in.c_str(), "", p, out.c_str())) << logic->GetErrorMessage();
  const Corresponded right = readCorresponded(out + "/corresponded/VSD001.vtp");
  const Corresponded mirrored = readCorresponded(out + "/corresponded/VSD001-left.vtp");
  const double distance = (right.points - mirrored.points).rowwise().norm().mean();
  std::cout << "the right femur and its mirror image as a left one: " << distance
            << " mm (mean landmark distance in the model frame)\n";
  EXPECT_LE(distance, 0.1);
  // In their own coordinates they are each other's mirror images, landmark by landmark.
  Eigen::Matrix<double, Eigen::Dynamic, 3> back = mirrored.input;
  back.col(0) = -back.col(0);
  EXPECT_LE((back - right.input).rowwise().norm().mean(), 0.1);
}
