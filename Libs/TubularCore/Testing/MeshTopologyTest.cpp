#include "Mesh/MeshTopology.h"
#include "Core/Errors.h"
#include "Mesh/MeshCleaning.h"
#include "Phantoms/DefectPhantoms.h"
#include "Phantoms/TubePhantoms.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace tubular;

TEST(MeshTopology, CylinderIsAGenusZeroTubeWithTwoLoops)
{
  const TriangleMesh mesh = phantoms::openCylinder(1.0, 3.0, 20, 10);
  const TopologyReport report = analyzeTopology(mesh);
  EXPECT_EQ(report.componentCount, 1);
  ASSERT_EQ(report.boundaryLoopSizes.size(), 2u);
  EXPECT_EQ(report.boundaryLoopSizes[0], 20);
  EXPECT_EQ(report.boundaryLoopSizes[1], 20);
  EXPECT_EQ(report.eulerCharacteristic, 0);
  EXPECT_EQ(report.genus, 0);
  EXPECT_TRUE(report.orientable);
  EXPECT_EQ(report.inconsistentlyOrientedEdgeCount, 0);
  EXPECT_TRUE(tubeProblems(report).empty());
}

TEST(MeshTopology, ClosedBoneIsGenusZeroWithoutBoundary)
{
  const TopologyReport report = analyzeTopology(phantoms::boneLikeSurface(100.0, 3000));
  EXPECT_TRUE(report.isClosed());
  EXPECT_EQ(report.genus, 0);
  EXPECT_EQ(report.eulerCharacteristic, 2);
}

TEST(MeshTopology, RejectsSurfaceWithThreeBoundaries)
{
  const TopologyReport report = analyzeTopology(phantoms::cylinderWithSideHole());
  ASSERT_EQ(report.boundaryLoopSizes.size(), 3u);
  EXPECT_EQ(report.boundaryLoopSizes[0], 16);
  EXPECT_EQ(report.boundaryLoopSizes[1], 16);
  EXPECT_EQ(report.boundaryLoopSizes[2], 6);
  const auto problems = tubeProblems(report);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0], "3 boundary loops (16, 16, 6 edges); a tube has exactly 2");
  EXPECT_THROW(validateTube(phantoms::cylinderWithSideHole()), TopologyError);
}

TEST(MeshTopology, RejectsTubeWithHandle)
{
  const TopologyReport report = analyzeTopology(phantoms::torusWithTwoHoles());
  EXPECT_EQ(report.boundaryLoopSizes.size(), 2u);
  EXPECT_EQ(report.genus, 1);
  const auto problems = tubeProblems(report);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0], "genus 1 (1 handle); a tube has genus 0");
}

TEST(MeshTopology, ReportsNonManifoldEdge)
{
  const TopologyReport report = analyzeTopology(phantoms::cylinderWithFin());
  EXPECT_EQ(report.nonManifoldEdgeCount, 1);
  EXPECT_NE(tubeProblems(report).front().find("non-manifold edges"), std::string::npos);
}

TEST(MeshTopology, ReportsNonManifoldVertexWhereTwoSheetsTouch)
{
  // Two triangles sharing only a vertex: a bow tie.
  TriangleMesh mesh;
  mesh.V.resize(5, 3);
  mesh.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, -1, 0, 0, 0, -1, 0;
  mesh.F.resize(2, 3);
  mesh.F << 0, 1, 2, 0, 3, 4;
  const TopologyReport report = analyzeTopology(mesh);
  EXPECT_EQ(report.nonManifoldVertexCount, 1);
  EXPECT_EQ(report.nonManifoldVertices.at(0), 0);
}

TEST(MeshTopology, CountsComponents)
{
  const TopologyReport report = analyzeTopology(phantoms::twoCylinders());
  EXPECT_EQ(report.componentCount, 2);
  EXPECT_EQ(report.boundaryLoopSizes.size(), 4u);
}

TEST(MeshTopology, DetectsInconsistentOrientationAndNonOrientability)
{
  TriangleMesh mesh = phantoms::openCylinder(1.0, 2.0, 12, 6);
  std::swap(mesh.F(5, 1), mesh.F(5, 2));
  const TopologyReport flippedOne = analyzeTopology(mesh);
  EXPECT_EQ(flippedOne.inconsistentlyOrientedEdgeCount, 3);
  EXPECT_TRUE(flippedOne.orientable);

  // A Moebius band: a strip whose ends are glued with a half twist.
  const int n = 12;
  TriangleMesh moebius;
  moebius.V.resize(2 * n, 3);
  for (int i = 0; i < n; ++i)
  {
    const double t = 2.0 * M_PI * i / n;
    for (int side = 0; side < 2; ++side)
    {
      const double w = side == 0 ? -0.3 : 0.3;
      moebius.V.row(2 * i + side) << (1 + w * std::cos(t / 2)) * std::cos(t),
          (1 + w * std::cos(t / 2)) * std::sin(t), w * std::sin(t / 2);
    }
  }
  moebius.F.resize(2 * n, 3);
  for (int i = 0; i < n; ++i)
  {
    const int a = 2 * i, b = 2 * i + 1;
    const int c = i + 1 < n ? 2 * (i + 1) : 1, d = i + 1 < n ? 2 * (i + 1) + 1 : 0;
    moebius.F.row(2 * i) << a, c, b;
    moebius.F.row(2 * i + 1) << b, c, d;
  }
  const TopologyReport band = analyzeTopology(moebius);
  EXPECT_FALSE(band.orientable);
  EXPECT_EQ(band.boundaryLoopSizes.size(), 1u);
}

TEST(MeshTopology, ReportsDegenerateTriangles)
{
  TriangleMesh mesh = phantoms::openCylinder(1.0, 2.0, 12, 6);
  mesh.F(3, 2) = mesh.F(3, 1);
  const TopologyReport report = analyzeTopology(mesh);
  EXPECT_EQ(report.degenerateFaceCount, 1);
  EXPECT_EQ(report.degenerateFaces.at(0), 3);
}

TEST(MeshCleaning, MergesBitIdenticalVertices)
{
  // A triangle soup of a cylinder, as an STL file stores it.
  const TriangleMesh mesh = phantoms::openCylinder(1.0, 2.0, 12, 6);
  TriangleMesh soup;
  soup.V.resize(3 * mesh.faceCount(), 3);
  soup.F.resize(mesh.faceCount(), 3);
  for (int f = 0; f < mesh.faceCount(); ++f)
  {
    for (int k = 0; k < 3; ++k)
    {
      soup.V.row(3 * f + k) = mesh.V.row(mesh.F(f, k));
      soup.F(f, k) = 3 * f + k;
    }
  }
  const DerivedMesh merged = mergeDuplicateVertices(soup);
  EXPECT_EQ(merged.mesh.vertexCount(), mesh.vertexCount());
  EXPECT_EQ(merged.mesh.faceCount(), mesh.faceCount());
  EXPECT_TRUE(tubeProblems(analyzeTopology(merged.mesh)).empty());
}
