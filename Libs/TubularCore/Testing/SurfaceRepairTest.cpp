#include "Segmentation/SurfaceRepair.h"
#include "Core/Errors.h"
#include "Mesh/Handles.h"
#include "Mesh/MeshConnectivity.h"
#include "Mesh/MeshGeometry.h"
#include "Mesh/MeshTopology.h"
#include "Mesh/TriangleTree.h"
#include "Phantoms/DefectPhantoms.h"
#include "Phantoms/TubePhantoms.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace tubular;

namespace
{

constexpr double kPi = 3.14159265358979323846;

// Distance of p from the segment ab.
double segmentDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b)
{
  const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
  return (p - (a + t * (b - a))).norm();
}

phantoms::ColonSpec smallColon()
{
  phantoms::ColonSpec spec;
  spec.vertexCount = 15000;
  spec.sessilePolyps = 2;
  spec.pedunculatedPolyps = 1;
  return spec;
}

} // namespace

TEST(HandleCut, ATorusIsCutAlongItsMeridian)
{
  // Major radius 3, minor 1: the shortest loop that does not bound a disc is a meridian circle,
  // 2 pi long (the inner equator is 4 pi).
  const TriangleMesh torus = phantoms::torus(3.0, 1.0, 24, 48);
  const HandleCut cut = cutHandles(torus);
  ASSERT_EQ(cut.cuts.size(), 1u);
  EXPECT_NEAR(cut.cuts[0].length, 2.0 * kPi, 0.1);
  const TopologyReport after = analyzeTopology(cut.mesh);
  EXPECT_TRUE(after.isClosed());
  EXPECT_TRUE(after.isCleanManifold());
  EXPECT_EQ(after.genus, 0);
  // Away from the loop nothing moved.
  std::vector<char> onLoop(torus.vertexCount(), 0);
  for (const int v : cut.cuts[0].vertices)
  {
    onLoop[v] = 1;
  }
  for (int v = 0; v < torus.vertexCount(); ++v)
  {
    if (!onLoop[v])
    {
      EXPECT_EQ((cut.mesh.V.row(v) - torus.V.row(v)).norm(), 0.0) << v;
    }
  }
}

TEST(SurfaceRepair, AFoldTouchingTheOppositeWallIsCutAtItsNeck)
{
  std::array<Eigen::Vector3d, 2> ends;
  const double neck = 0.3;
  const TriangleMesh input = phantoms::colonWithTouchingFolds(smallColon(), false, neck, &ends);
  const TopologyReport before = analyzeTopology(input);
  ASSERT_EQ(before.genus, 1);
  EXPECT_EQ(repairableDefect(before), "genus 1 (1 handle)");

  SurfaceRepairReport report;
  const TriangleMesh repaired = repairSurface(input, {}, report);
  EXPECT_EQ(report.method, "cut");
  EXPECT_TRUE(report.reopened);
  const TopologyReport after = analyzeTopology(repaired);
  EXPECT_EQ(after.genus, 0);
  EXPECT_TRUE(after.isCleanManifold());
  // The ends are the input's own.
  EXPECT_EQ(after.boundaryLoopSizes, before.boundaryLoopSizes);
  // Cut where the bridge is narrowest: a loop about 2 pi x 0.3 mm long, at the bridge's middle.
  ASSERT_EQ(report.handles.size(), 1u);
  ASSERT_EQ(report.cutLengths.size(), 1u);
  EXPECT_LT(report.cutLengths[0], 2.0 * kPi * neck * 1.6);
  const Eigen::Vector3d middle = 0.5 * (ends[0] + ends[1]);
  EXPECT_LT((report.handles[0] - middle).norm(), 0.15 * (ends[1] - ends[0]).norm())
      << report.summary();
  // Away from the handle the repaired surface is the input.
  const TriangleTree tree(input.V, input.F);
  double sum = 0.0;
  int count = 0;
  for (int v = 0; v < repaired.vertexCount(); ++v)
  {
    const Eigen::Vector3d p = repaired.V.row(v).transpose();
    if (segmentDistance(p, ends[0], ends[1]) > 10.0)
    {
      sum += tree.closestPoint(p).distance;
      ++count;
    }
  }
  ASSERT_GT(count, input.vertexCount() / 2);
  EXPECT_LT(sum / count, 1e-9);
  EXPECT_LT(report.meanDistance, 0.5);
  EXPECT_NE(report.summary().find("cut along the shortest loop"), std::string::npos);
}

TEST(SurfaceRepair, AClosedColonWithAHandleOpensAtTheGivenPoints)
{
  const phantoms::ColonSpec spec = smallColon();
  const TriangleMesh open = phantoms::colonPhantom(spec).mesh;
  const auto loops = boundaryLoops(open, buildConnectivity(open));
  ASSERT_EQ(loops.size(), 2u);
  const TriangleMesh closed = phantoms::colonWithTouchingFolds(spec, true, 0.3);
  ASSERT_TRUE(analyzeTopology(closed).isClosed());

  TubeParameterizationOptions options;
  options.preparation.openClosedSurface = true;
  options.preparation.opening.centres =
      std::array<Eigen::Vector3d, 2>{loopCentroid(open, loops[1]), loopCentroid(open, loops[0])};
  SurfaceRepairReport report;
  const TubeParameterization result = parameterizeRepairedTube(closed, options, {}, report);
  EXPECT_TRUE(report.repaired);
  EXPECT_TRUE(result.tube.opened);
  EXPECT_TRUE(result.distortion.flippedFaces.empty());
  // Opened at the two points asked for: each boundary's centre lies near one of them.
  const auto openedLoops = boundaryLoops(result.tube.mesh, buildConnectivity(result.tube.mesh));
  ASSERT_EQ(openedLoops.size(), 2u);
  for (const auto& loop : openedLoops)
  {
    const Eigen::Vector3d c = loopCentroid(result.tube.mesh, loop);
    const double nearest = std::min((c - loopCentroid(open, loops[0])).norm(),
                                    (c - loopCentroid(open, loops[1])).norm());
    EXPECT_LT(nearest, 5.0);
  }
  for (const int v : result.tube.inputVertex)
  {
    ASSERT_GE(v, 0);
    ASSERT_LT(v, closed.vertexCount());
  }

  // With the repair off: refused, with the handle's place and the remedy, and no word about
  // opening a surface that was asked to be opened.
  TubeRepairOptions off;
  off.enabled = false;
  try
  {
    parameterizeRepairedTube(closed, options, off, report);
    ADD_FAILURE() << "a surface with a handle was accepted with the repair off";
  }
  catch (const TopologyError& error)
  {
    const std::string message = error.what();
    EXPECT_NE(message.find("genus 1 (1 handle)"), std::string::npos) << message;
    EXPECT_NE(message.find("handles near ("), std::string::npos) << message;
    EXPECT_NE(message.find("the repair is off"), std::string::npos) << message;
    EXPECT_EQ(message.find("open it"), std::string::npos) << message;
  }
}

TEST(SurfaceRepair, RepairSettingsFromParameterValues)
{
  EXPECT_TRUE(tubeRepairOptions(nullptr, nullptr).enabled);
  EXPECT_TRUE(tubeRepairOptions("", "").enabled);
  EXPECT_FALSE(tubeRepairOptions("false", "0").enabled);
  EXPECT_DOUBLE_EQ(tubeRepairOptions("true", "0.4").surface.resolution, 0.4);
  EXPECT_THROW(tubeRepairOptions("true", "-1"), InvalidInputError);
}
