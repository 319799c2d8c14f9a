#include "Mesh/PathInsertion.h"
#include "Core/Errors.h"
#include "Mesh/MeshConnectivity.h"
#include "Mesh/MeshGeometry.h"
#include "Mesh/MeshTopology.h"
#include "Phantoms/TubePhantoms.h"

#include <gtest/gtest.h>

using namespace tubular;

TEST(PathInsertion, SplitsCrossedFacesWithoutLosingArea)
{
  const TriangleMesh mesh = phantoms::openCylinder(1.0, 2.0, 12, 5);
  const MeshConnectivity c = buildConnectivity(mesh);
  // From vertex 1 on the first ring across edge 12-13 of face (1, 13, 12), then to vertex 24 of
  // the face (12, 13, 24) beyond it.
  std::vector<SurfacePoint> points = {SurfacePoint::atVertex(1)};
  const int e1 = c.findEdge(12, 13);
  points.push_back(SurfacePoint::onEdge(e1, 0.5));
  points.push_back(SurfacePoint::atVertex(24)); // ring 2, vertex 0
  const PathInsertion inserted = insertPath(mesh, c, points);
  EXPECT_EQ(inserted.mesh.vertexCount(), mesh.vertexCount() + 1);
  EXPECT_EQ(inserted.mesh.faceCount(), mesh.faceCount() + 2);
  EXPECT_NEAR(surfaceArea(inserted.mesh), surfaceArea(mesh), 1e-12 * surfaceArea(mesh));
  const MeshConnectivity rc = buildConnectivity(inserted.mesh);
  ASSERT_EQ(inserted.path.size(), 3u);
  for (size_t k = 0; k + 1 < inserted.path.size(); ++k)
  {
    EXPECT_GE(rc.findEdge(inserted.path[k], inserted.path[k + 1]), 0);
  }
  const TopologyReport report = analyzeTopology(inserted.mesh, rc);
  EXPECT_TRUE(tubeProblems(report).empty());
  EXPECT_EQ(report.inconsistentlyOrientedEdgeCount, 0);
}

TEST(PathInsertion, RefusesPointsThatShareNoFace)
{
  const TriangleMesh mesh = phantoms::openCylinder(1.0, 2.0, 12, 5);
  const MeshConnectivity c = buildConnectivity(mesh);
  EXPECT_THROW(insertPath(mesh, c, {SurfacePoint::atVertex(0), SurfacePoint::atVertex(40)}),
               InvalidInputError);
}
