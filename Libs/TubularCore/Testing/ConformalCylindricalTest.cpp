#include "Parameterization/ConformalCylindrical.h"
#include "Mesh/MeshConnectivity.h"
#include "Mesh/TubePreparation.h"
#include "Parameterization/Distortion.h"
#include "Parameterization/TubeParameterization.h"
#include "Phantoms/TubePhantoms.h"
#include "TestSupport.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace tubular;

namespace
{

TubeParameterization conformal(const TriangleMesh& mesh, TubeParameterizationOptions options = {})
{
  options.method = ParameterizationMethod::Conformal;
  return parameterizeTube(mesh, options);
}

} // namespace

TEST(ConformalCylindrical, AnnulusLengthIsLogOfRadiusRatio)
{
  const TriangleMesh annulus = phantoms::planarAnnulus(1.0, 3.0, 96, 25);
  const TubeParameterization result = conformal(annulus);
  EXPECT_NEAR(result.map.length, std::log(3.0), 0.005 * std::log(3.0));
  EXPECT_TRUE(result.distortion.flippedFaces.empty());
  EXPECT_TRUE(result.distortion.degenerateFaces.empty());
  // The angle is the polar angle (either sense: a flat annulus has no outside) plus a constant.
  Eigen::VectorXd polar(annulus.vertexCount()), angle = result.map.uv.col(0);
  for (int v = 0; v < annulus.vertexCount(); ++v)
  {
    polar[v] = std::atan2(result.tube.mesh.V(v, 1), result.tube.mesh.V(v, 0));
  }
  const double same = test::maxAngleDeviation(angle, polar);
  const double opposite = test::maxAngleDeviation(angle, -polar);
  EXPECT_LT(std::min(same, opposite), 0.01);
}

TEST(ConformalCylindrical, PrismLengthIsExactForDevelopableSurface)
{
  const int N = 12;
  const double r = 1.5, L = 4.0;
  const TriangleMesh prism = phantoms::openCylinder(r, L, N, 9, false);
  const TubeParameterization result = conformal(prism);
  const double exact = M_PI * L / (N * r * std::sin(M_PI / N));
  EXPECT_NEAR(result.map.length / exact, 1.0, 1e-8);
  EXPECT_NEAR(result.distortion.totalAngle, 1.0, 1e-8);
  EXPECT_NEAR(result.distortion.totalDirichlet, 1.0, 1e-8);
  EXPECT_NEAR(result.distortion.totalArea, 1.0, 1e-8);
}

TEST(ConformalCylindrical, MapDoesNotDependOnTheSeam)
{
  const TriangleMesh vessel = phantoms::curvedVessel(3.0, 40.0, 48, 120);
  const PreparedTube tube = prepareTube(vessel);
  ConformalOptions first, second;
  // The default seam starts wherever the shortest path does; force a start half a turn away.
  const MeshConnectivity c = buildConnectivity(tube.mesh);
  first.seamStartVertex = tube.ends.first[0];
  second.seamStartVertex = tube.ends.first[tube.ends.first.size() / 2];
  const CylindricalMap a = conformalCylindricalMap(tube.mesh, tube.ends, first);
  const CylindricalMap b = conformalCylindricalMap(tube.mesh, tube.ends, second);
  EXPECT_NEAR(a.length, b.length, 1e-9 * a.length);
  EXPECT_LT(test::maxAngleDeviation(a.uv.col(0), b.uv.col(0)), 1e-6);
  EXPECT_LT((a.uv.col(1) - b.uv.col(1)).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(ConformalCylindrical, CurvedTubesAreMappedWithoutFlipsAndNearlyConformally)
{
  const TriangleMesh shapes[] = {
      phantoms::curvedVessel(3.0, 40.0, 48, 160),
      phantoms::coneFrustum(2.0, 1.0, 10.0, 48, 60),
      phantoms::swollenTube(1.0, 4.0, 20.0, 64, 120),
  };
  for (const TriangleMesh& mesh : shapes)
  {
    const TubeParameterization result = conformal(mesh);
    EXPECT_TRUE(result.distortion.flippedFaces.empty());
    EXPECT_LE(result.distortion.totalAngle, 1.01);
    EXPECT_LE(result.distortion.totalDirichlet, 1.03);
  }
}

TEST(ConformalCylindrical, ColonPhantomIsMappedWithoutFlipsAndNearlyConformally)
{
  phantoms::ColonSpec spec;
  spec.vertexCount = 30000;
  const phantoms::ColonPhantom colon = phantoms::colonPhantom(spec);
  const TubeParameterization result = conformal(colon.mesh);
  EXPECT_TRUE(result.distortion.flippedFaces.empty());
  EXPECT_LE(result.distortion.totalAngle, 1.01);
  EXPECT_LE(result.distortion.totalDirichlet, 1.03);
  // Conformal maps shrink the wide parts: the area distortion is far from 1.
  EXPECT_GT(result.distortion.totalArea, 1.1);
}

TEST(ConformalCylindrical, ConeLengthMatchesTheLogarithmicFormula)
{
  // A frustum of slant length s between radii r0 > r1 develops onto an annular sector whose
  // conformal modulus gives h = ln(r0 / r1) * s / (r0 - r1) for the unit circle.
  const double r0 = 2.0, r1 = 1.0, length = 3.0;
  const TubeParameterization result = conformal(phantoms::coneFrustum(r0, r1, length, 96, 80));
  const double slant = std::hypot(length, r0 - r1);
  const double exact = std::log(r0 / r1) * slant / (r0 - r1);
  EXPECT_NEAR(result.map.length / exact, 1.0, 0.005);
}

TEST(ConformalCylindrical, PinsLandWhereAsked)
{
  const TriangleMesh vessel = phantoms::curvedVessel(3.0, 40.0, 48, 120);
  const PreparedTube tube = prepareTube(vessel);
  const CylindricalMap free = conformalCylindricalMap(tube.mesh, tube.ends);
  // A vertex next to the seam (angle just above 0) and one across the tube.
  int nearSeam = -1, across = -1;
  for (int v = 0; v < tube.mesh.vertexCount(); ++v)
  {
    const double a = free.uv(v, 0), z = free.uv(v, 1) / free.length;
    if (z > 0.4 && z < 0.6 && a > 0.02 && a < 0.2 && nearSeam < 0)
    {
      nearSeam = v;
    }
    if (z > 0.2 && z < 0.3 && std::abs(a - M_PI) < 0.2 && across < 0)
    {
      across = v;
    }
  }
  ASSERT_GE(nearSeam, 0);
  ASSERT_GE(across, 0);
  ConformalOptions options;
  options.pins = {{nearSeam, 6.2, free.uv(nearSeam, 1) * 1.05},
                  {across, 3.3, free.uv(across, 1) * 0.95}};
  const CylindricalMap pinned = conformalCylindricalMap(tube.mesh, tube.ends, options);
  for (const ParameterPin& pin : options.pins)
  {
    EXPECT_NEAR(std::remainder(pinned.uv(pin.vertex, 0) - pin.angle, kTwoPi), 0.0, 1e-12);
    EXPECT_NEAR(pinned.uv(pin.vertex, 1), pin.axial, 1e-12);
  }
  EXPECT_TRUE(measureDistortion(tube.mesh, pinned).flippedFaces.empty());
}

TEST(ConformalCylindrical, PinningAtTheFreePositionReproducesTheFreeMap)
{
  const TriangleMesh vessel = phantoms::curvedVessel(3.0, 40.0, 48, 120);
  const PreparedTube tube = prepareTube(vessel);
  const CylindricalMap free = conformalCylindricalMap(tube.mesh, tube.ends);
  const int v = tube.mesh.vertexCount() / 2;
  ConformalOptions options;
  options.pins = {{v, free.uv(v, 0), free.uv(v, 1)}};
  const CylindricalMap pinned = conformalCylindricalMap(tube.mesh, tube.ends, options);
  EXPECT_NEAR(pinned.length, free.length, 1e-9 * free.length);
  double worst = 0.0;
  for (int i = 0; i < tube.mesh.vertexCount(); ++i)
  {
    worst = std::max(worst, std::abs(std::remainder(pinned.uv(i, 0) - free.uv(i, 0), kTwoPi)));
    worst = std::max(worst, std::abs(pinned.uv(i, 1) - free.uv(i, 1)));
  }
  EXPECT_LT(worst, 1e-9);
}

TEST(ConformalCylindrical, ReversedAndRenumberedTubeGivesTheSameMap)
{
  const TriangleMesh vessel = phantoms::curvedVessel(3.0, 40.0, 40, 100);
  std::vector<int> newIndex;
  const TriangleMesh shuffled = test::renumberedAndReversed(vessel, newIndex);
  const TubeParameterization a = conformal(vessel);
  const TubeParameterization b = conformal(shuffled);
  EXPECT_NEAR(a.map.length, b.map.length, 1e-9 * a.map.length);
  Eigen::VectorXd angleA(vessel.vertexCount()), angleB(vessel.vertexCount());
  double axialDifference = 0.0;
  for (int v = 0; v < vessel.vertexCount(); ++v)
  {
    angleA[v] = a.map.uv(v, 0);
    angleB[v] = b.map.uv(newIndex[v], 0);
    axialDifference =
        std::max(axialDifference, std::abs(a.map.uv(v, 1) - b.map.uv(newIndex[v], 1)));
  }
  EXPECT_LT(axialDifference, 1e-9);
  // Same sense of rotation, not mirrored.
  EXPECT_LT(test::maxAngleDeviation(angleA, angleB), 1e-9);
}

TEST(ConformalCylindrical, FirstEndIsTheInferiorOneAndTheAngleIsThePolarAngle)
{
  // A cylinder around +z whose first ring is at the top: the rule makes z = 0 the first end
  // and the angle the usual polar angle.
  TriangleMesh cylinder = phantoms::openCylinder(2.0, 6.0, 32, 20);
  cylinder.V.col(2) = 6.0 - cylinder.V.col(2).array();
  cylinder.V.col(1) = -cylinder.V.col(1); // keep outward faces after the mirror
  const TubeParameterization result = conformal(cylinder);
  Eigen::VectorXd polar(cylinder.vertexCount());
  double axialError = 0.0;
  for (int v = 0; v < cylinder.vertexCount(); ++v)
  {
    const auto& x = result.tube.mesh.V;
    polar[v] = std::atan2(x(v, 1), x(v, 0));
    axialError =
        std::max(axialError, std::abs(result.map.uv(v, 1) / result.map.length - x(v, 2) / 6.0));
  }
  EXPECT_LT(axialError, 1e-9);
  EXPECT_LT(test::maxAngleDeviation(result.map.uv.col(0), polar), 1e-3);
}

TEST(ConformalCylindrical, NamedFirstEndPointOverridesTheRule)
{
  const TriangleMesh cylinder = phantoms::openCylinder(2.0, 6.0, 32, 20);
  TubeParameterizationOptions options;
  options.preparation.firstEndPoint = Eigen::Vector3d(0.0, 0.0, 6.5);
  const TubeParameterization result = conformal(cylinder, options);
  for (int v = 0; v < cylinder.vertexCount(); ++v)
  {
    EXPECT_NEAR(result.map.uv(v, 1) / result.map.length, 1.0 - result.tube.mesh.V(v, 2) / 6.0,
                1e-9);
  }
}
