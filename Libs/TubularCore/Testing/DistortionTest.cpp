#include "Parameterization/Distortion.h"
#include "Mesh/MeshGeometry.h"
#include "Phantoms/TubePhantoms.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace tubular;

namespace
{

// The unrolled map of a prism tube (aligned rings, planar faces): arc length around and height,
// scaled to the cylinder, with the axial coordinate stretched by `axialStretch`.
CylindricalMap unrolledPrism(const TriangleMesh& prism, int around, double length,
                             double axialStretch)
{
  const double side = (prism.V.row(1) - prism.V.row(0)).norm();
  const double perimeter = around * side;
  CylindricalMap map;
  map.length = kTwoPi * length / perimeter * axialStretch;
  map.uv.resize(prism.vertexCount(), 2);
  for (int v = 0; v < prism.vertexCount(); ++v)
  {
    map.uv(v, 0) = kTwoPi * (v % around) / around;
    map.uv(v, 1) = prism.V(v, 2) / length * map.length;
  }
  return map;
}

} // namespace

TEST(Distortion, IsometryScoresOneEverywhere)
{
  const int around = 10;
  const TriangleMesh prism = phantoms::openCylinder(2.0, 5.0, around, 6, false);
  const DistortionReport report = measureDistortion(prism, unrolledPrism(prism, around, 5.0, 1.0));
  EXPECT_NEAR(report.totalDirichlet, 1.0, 1e-12);
  EXPECT_NEAR(report.totalStretch, 1.0, 1e-12);
  EXPECT_NEAR(report.totalArea, 1.0, 1e-12);
  EXPECT_NEAR(report.totalAngle, 1.0, 1e-12);
  EXPECT_TRUE(report.flippedFaces.empty());
  EXPECT_TRUE(report.degenerateFaces.empty());
}

TEST(Distortion, AxialStretchOfTwoGivesTheAnalyticValues)
{
  // Singular values proportional to 1 and 2, normalized to a product of 1: 1/sqrt(2), sqrt(2).
  const int around = 10;
  const TriangleMesh prism = phantoms::openCylinder(2.0, 5.0, around, 6, false);
  const DistortionReport report = measureDistortion(prism, unrolledPrism(prism, around, 5.0, 2.0));
  EXPECT_NEAR(report.totalArea, 1.0, 1e-12);
  EXPECT_NEAR(report.totalAngle, 1.25, 1e-12);
  EXPECT_NEAR(report.totalDirichlet, 1.25, 1e-12);
  EXPECT_NEAR(report.totalStretch, std::sqrt(5.0) / 2.0, 1e-12);
  for (int f = 0; f < prism.faceCount(); ++f)
  {
    EXPECT_NEAR(report.angle[f], 1.25, 1e-12);
  }
}

TEST(Distortion, ReportsFlippedTrianglesByTheirIds)
{
  const int around = 10;
  const TriangleMesh prism = phantoms::openCylinder(2.0, 5.0, around, 6, false);
  CylindricalMap map = unrolledPrism(prism, around, 5.0, 1.0);
  // Push an interior vertex past its neighbours: the faces around it fold over.
  const int v = 2 * around + 4;
  map.uv(v, 1) += 2.5 * (map.uv(3 * around, 1) - map.uv(2 * around, 1));
  const DistortionReport report = measureDistortion(prism, map);
  ASSERT_FALSE(report.flippedFaces.empty());
  for (int f : report.flippedFaces)
  {
    EXPECT_TRUE(prism.F(f, 0) == v || prism.F(f, 1) == v || prism.F(f, 2) == v);
  }
}
