#include "Mesh/TubePreparation.h"
#include "Core/Errors.h"
#include "Mesh/BoundaryEars.h"
#include "Mesh/Decimation.h"
#include "Mesh/MeshConnectivity.h"
#include "Mesh/MeshGeometry.h"
#include "Mesh/MeshTopology.h"
#include "Mesh/SurfaceOpening.h"
#include "Phantoms/DefectPhantoms.h"
#include "Phantoms/TubePhantoms.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <limits>

using namespace tubular;

namespace
{

std::string refusal(const TriangleMesh& mesh, const TubePreparationOptions& options = {})
{
  try
  {
    prepareTube(mesh, options);
  }
  catch (const Error& error)
  {
    return error.what();
  }
  return "";
}

} // namespace

TEST(TubePreparation, OrientsFacesOutward)
{
  const TriangleMesh inward = reversedWinding(phantoms::openCylinder(1.0, 3.0, 24, 12));
  const PreparedTube tube = prepareTube(inward);
  EXPECT_EQ(tube.reorientedFaceCount, inward.faceCount());
  const MeshConnectivity c = buildConnectivity(tube.mesh);
  EXPECT_GT(cappedSignedVolume(tube.mesh, boundaryLoops(tube.mesh, c)), 0.0);
}

TEST(TubePreparation, MakesMixedOrientationConsistent)
{
  TriangleMesh mesh = phantoms::openCylinder(1.0, 3.0, 24, 12);
  for (int f = 0; f < mesh.faceCount(); f += 3)
  {
    std::swap(mesh.F(f, 1), mesh.F(f, 2));
  }
  const PreparedTube tube = prepareTube(mesh);
  EXPECT_EQ(tube.topology.inconsistentlyOrientedEdgeCount, 0);
  const MeshConnectivity c = buildConnectivity(tube.mesh);
  EXPECT_GT(cappedSignedVolume(tube.mesh, boundaryLoops(tube.mesh, c)), 0.0);
}

TEST(TubePreparation, RefusesClosedSurfaceUnlessAskedToOpenIt)
{
  const TriangleMesh bone = phantoms::boneLikeSurface(120.0, 4000);
  EXPECT_NE(refusal(bone).find("closed surface"), std::string::npos);
  TubePreparationOptions options;
  options.openClosedSurface = true;
  const PreparedTube tube = prepareTube(bone, options);
  EXPECT_TRUE(tube.opened);
  EXPECT_EQ(tube.topology.boundaryLoopSizes.size(), 2u);
  EXPECT_EQ(tube.topology.genus, 0);
  EXPECT_EQ(tube.topology.componentCount, 1);
}

TEST(TubePreparation, RefusesEveryKindOfNonTube)
{
  EXPECT_EQ(refusal(phantoms::cylinderWithSideHole()),
            "3 boundary loops (16, 16, 6 edges); a tube has exactly 2");
  EXPECT_EQ(refusal(phantoms::torusWithTwoHoles()), "genus 1 (1 handle); a tube has genus 0");
  EXPECT_NE(refusal(phantoms::cylinderWithFin()).find("non-manifold edge"), std::string::npos);
  EXPECT_NE(refusal(phantoms::twoCylinders()).find("2 separate components"), std::string::npos);
  EXPECT_EQ(refusal(TriangleMesh{}), "the surface has no triangles");
  TriangleMesh nan = phantoms::openCylinder(1.0, 3.0, 12, 6);
  nan.V(7, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(refusal(nan), "vertex 7 has a NaN or infinite coordinate");
  TriangleMesh badIndex = phantoms::openCylinder(1.0, 3.0, 12, 6);
  badIndex.F(2, 0) = 1000;
  EXPECT_NE(refusal(badIndex).find("refers to vertex 1000"), std::string::npos);
  // A closed torus cannot be opened into a tube.
  TubePreparationOptions open;
  open.openClosedSurface = true;
  EXPECT_NE(refusal(phantoms::torus(), open).find("genus 1"), std::string::npos);
}

namespace
{

// A cylinder whose first ring has an ear (0, 1, 2): faces 0 and 1 of the staggered grid are
// rebuilt so that one face has all three corners on the boundary.
TriangleMesh cylinderWithEar()
{
  TriangleMesh mesh = phantoms::openCylinder(1.0, 2.0, 12, 4);
  // The staggered grid starts with faces 0 = (0, 1, 12), 1 = (1, 13, 12), 2 = (1, 2, 13).
  // Flip edge 1-13 of faces 1 and 2, then edge 1-12 of faces 0 and 1: face 0 becomes the ear.
  mesh.F.row(1) << 12, 1, 2;
  mesh.F.row(2) << 12, 2, 13;
  mesh.F.row(0) << 0, 1, 2;
  mesh.F.row(1) << 0, 2, 12;
  return mesh;
}

} // namespace

TEST(TubePreparation, FlipsEarsAndReportsThem)
{
  const TriangleMesh mesh = cylinderWithEar();
  ASSERT_EQ(findBoundaryEars(mesh).size(), 1u);
  const PreparedTube tube = prepareTube(mesh);
  EXPECT_EQ(tube.flippedEarCount, 1);
  EXPECT_TRUE(tube.remainingEars.empty());
  EXPECT_TRUE(findBoundaryEars(tube.mesh).empty());
  EXPECT_TRUE(tubeProblems(analyzeTopology(tube.mesh)).empty());
}

TEST(BoundaryEars, TrimmingRemovesTheEarTip)
{
  const TriangleMesh mesh = cylinderWithEar();
  int trimmed = 0;
  const DerivedMesh result = trimEarTips(mesh, findBoundaryEars(mesh), trimmed);
  EXPECT_EQ(trimmed, 1);
  EXPECT_EQ(result.mesh.faceCount(), mesh.faceCount() - 1);
  EXPECT_EQ(result.mesh.vertexCount(), mesh.vertexCount() - 1); // the tip, vertex 1
  EXPECT_TRUE(findBoundaryEars(result.mesh).empty());
  EXPECT_TRUE(tubeProblems(analyzeTopology(result.mesh)).empty());
}

TEST(SurfaceOpening, OpensAtGivenPointsWithGivenRadius)
{
  const TriangleMesh bone = phantoms::boneLikeSurface(120.0, 6000);
  OpeningOptions options;
  options.centres = {{bone.V.row(bone.vertexCount() - 2).transpose(),
                      bone.V.row(bone.vertexCount() - 1).transpose()}};
  options.radius = 6.0;
  const OpenedSurface opened = openClosedSurface(bone, options);
  const TopologyReport report = analyzeTopology(opened.surface.mesh);
  EXPECT_EQ(report.boundaryLoopSizes.size(), 2u);
  EXPECT_EQ(report.genus, 0);
  // Every removed vertex was within the radius (along edges, so at least Euclidean).
  std::vector<char> kept(bone.vertexCount(), 0);
  for (int v : opened.surface.sourceVertex)
  {
    kept[v] = 1;
  }
  for (int v = 0; v < bone.vertexCount(); ++v)
  {
    if (!kept[v])
    {
      const double d = std::min((bone.V.row(v) - options.centres->at(0).transpose()).norm(),
                                (bone.V.row(v) - options.centres->at(1).transpose()).norm());
      EXPECT_LT(d, options.radius * 1.5);
    }
  }
  EXPECT_THROW(openClosedSurface(bone, OpeningOptions{options.centres, 200.0}), TopologyError);
}

TEST(TubePreparation, MergesCoincidentVerticesAndDropsTheirZeroAreaFaces)
{
  // Split one vertex of a cylinder into two coincident copies joined by a needle triangle,
  // as some exporters leave duplicated points.
  TriangleMesh mesh = phantoms::openCylinder(1.0, 3.0, 12, 6);
  const int v = 2 * 12 + 5;
  const int copy = mesh.vertexCount();
  mesh.V.conservativeResize(copy + 1, 3);
  mesh.V.row(copy) = mesh.V.row(v);
  // Faces around v keep using v except one, which uses the copy; then a needle (v, copy, w).
  int changed = -1;
  for (int f = 0; f < mesh.faceCount() && changed < 0; ++f)
  {
    for (int k = 0; k < 3; ++k)
    {
      if (mesh.F(f, k) == v)
      {
        mesh.F(f, k) = copy;
        changed = f;
        break;
      }
    }
  }
  mesh.F.conservativeResize(mesh.faceCount() + 1, 3);
  mesh.F.row(mesh.faceCount() - 1) << v, copy,
      mesh.F(changed, (cornerOf(mesh.F, changed, copy) + 1) % 3);
  EXPECT_GT(analyzeTopology(mesh).degenerateFaceCount, 0);
  const PreparedTube tube = prepareTube(mesh);
  EXPECT_EQ(tube.mergedVertexCount, 1);
  EXPECT_EQ(tube.droppedFaceCount, 1);
  EXPECT_EQ(tube.topology.degenerateFaceCount, 0);
  EXPECT_EQ(tube.mesh.vertexCount(), mesh.vertexCount() - 1);
}

TEST(BoundaryEars, BoundaryFansAreCutOffAlongTheirClosingEdge)
{
  // A strip whose bottom boundary dips under an interior vertex w joined only to three bottom
  // boundary vertices b1, b2, b3 and closed by the interior edge b1-b3.
  TriangleMesh mesh;
  mesh.V.resize(10, 3);
  mesh.V << -1, 0, 0, // 0 b0
      0, 0, 0,        // 1 b1
      1, -1, 0,       // 2 b2
      2, 0, 0,        // 3 b3
      3, 0, 0,        // 4 b4
      -1, 1, 0,       // 5 t0
      0, 1, 0,        // 6 t1
      2, 1, 0,        // 7 t3
      3, 1, 0,        // 8 t4
      1, -0.4, 0;     // 9 w
  mesh.F.resize(9, 3);
  mesh.F << 1, 2, 9, 2, 3, 9, 3, 1, 9, // the fan of w
      0, 1, 6, 0, 6, 5, 1, 3, 7, 1, 7, 6, 3, 4, 8, 3, 8, 7;
  int trimmed = 0;
  const DerivedMesh cut = trimBoundaryFans(mesh, trimmed);
  EXPECT_EQ(trimmed, 1);
  EXPECT_EQ(cut.mesh.faceCount(), 6);
  EXPECT_EQ(cut.mesh.vertexCount(), 8); // w and b2 are gone
  const TopologyReport report = analyzeTopology(cut.mesh);
  EXPECT_TRUE(report.isCleanManifold());
  ASSERT_EQ(report.boundaryLoopSizes.size(), 1u);
  EXPECT_EQ(report.boundaryLoopSizes[0], 8);

  // Joined also to t3 (on the top boundary), the ring of w has two interior edges: cutting it
  // would pinch the boundary, so it stays.
  TriangleMesh inner = mesh;
  inner.V.row(9) << 1, 0.5, 0;
  inner.F.row(2) << 3, 7, 9;
  inner.F.row(5) << 1, 9, 7; // w now also sees t3
  inner.F.row(0) << 1, 2, 9;
  int none = 0;
  trimBoundaryFans(inner, none);
  EXPECT_EQ(none, 0);
}

TEST(Decimation, KeepsTopologyVerticesAndTriangleShape)
{
  const TriangleMesh bone = phantoms::boneLikeSurface(150.0, 20000);
  const TriangleMesh tube = phantoms::openCylinder(10.0, 60.0, 64, 120);
  for (const TriangleMesh* input : {&bone, &tube})
  {
    const TopologyReport before = analyzeTopology(*input);
    const int target = input->faceCount() / 6;
    const TriangleMesh coarse = decimateMesh(*input, target);
    EXPECT_LE(coarse.faceCount(), target + 2);
    EXPECT_GT(coarse.faceCount(), target / 2);
    const TopologyReport after = analyzeTopology(coarse);
    EXPECT_TRUE(after.isCleanManifold());
    EXPECT_EQ(after.genus, before.genus);
    EXPECT_EQ(after.boundaryLoopSizes.size(), before.boundaryLoopSizes.size());
    // Half-edge collapses keep input positions: every vertex is an input vertex.
    for (int v = 0; v < coarse.vertexCount(); ++v)
    {
      double nearest = std::numeric_limits<double>::infinity();
      for (int w = 0; w < input->vertexCount(); ++w)
      {
        nearest = std::min(nearest, (coarse.V.row(v) - input->V.row(w)).squaredNorm());
      }
      ASSERT_EQ(nearest, 0.0);
    }
    // No sliver: longest edge over the height on it stays moderate.
    double worst = 0.0;
    for (int f = 0; f < coarse.faceCount(); ++f)
    {
      const Eigen::Vector3d a = coarse.V.row(coarse.F(f, 0)), b = coarse.V.row(coarse.F(f, 1)),
                            c = coarse.V.row(coarse.F(f, 2));
      const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
      const double height = (b - a).cross(c - a).norm() / longest;
      worst = std::max(worst, longest / height);
    }
    EXPECT_LT(worst, 12.0);
  }
  // Already small enough: returned as it is.
  EXPECT_EQ(decimateMesh(tube, tube.faceCount()).faceCount(), tube.faceCount());
}
