#include "Parameterization/TubeParameterization.h"
#include "Phantoms/TubePhantoms.h"
#include "TestSupport.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace tubular;

namespace
{

TubeParameterization haker(const TriangleMesh& mesh)
{
  TubeParameterizationOptions options;
  options.method = ParameterizationMethod::Haker;
  return parameterizeTube(mesh, options);
}

} // namespace

TEST(HakerCylindrical, AnnulusLengthConvergesToLogOfRadiusRatio)
{
  // Haker's length comes from the flux through the boundary faces alone, a first-order
  // estimate: it is a few percent off on a coarse annulus and the error halves with the ring
  // spacing.
  const TriangleMesh coarse = phantoms::planarAnnulus(1.0, 3.0, 96, 25);
  const TriangleMesh fine = phantoms::planarAnnulus(1.0, 3.0, 192, 49);
  const TubeParameterization result = haker(coarse);
  const double coarseError = std::abs(result.map.length / std::log(3.0) - 1.0);
  const double fineError = std::abs(haker(fine).map.length / std::log(3.0) - 1.0);
  EXPECT_EQ(result.map.method, "haker");
  EXPECT_LT(coarseError, 0.05);
  EXPECT_LT(fineError, 0.6 * coarseError);
  EXPECT_TRUE(result.distortion.flippedFaces.empty());
  Eigen::VectorXd polar(coarse.vertexCount());
  for (int v = 0; v < coarse.vertexCount(); ++v)
  {
    polar[v] = std::atan2(result.tube.mesh.V(v, 1), result.tube.mesh.V(v, 0));
  }
  const Eigen::VectorXd angle = result.map.uv.col(0);
  EXPECT_LT(std::min(test::maxAngleDeviation(angle, polar), test::maxAngleDeviation(angle, -polar)),
            0.02);
}

TEST(HakerCylindrical, AgreesWithTheConformalMethodOnACurvedVessel)
{
  const TriangleMesh vessel = phantoms::curvedVessel(3.0, 40.0, 48, 160);
  const TubeParameterization reference = haker(vessel);
  TubeParameterizationOptions options;
  options.method = ParameterizationMethod::Conformal;
  const TubeParameterization conformal = parameterizeTube(vessel, options);
  EXPECT_TRUE(reference.distortion.flippedFaces.empty());
  EXPECT_NEAR(reference.map.length / conformal.map.length, 1.0, 0.02);
  EXPECT_LE(reference.distortion.totalAngle, 1.02);
  // Both are conformal maps of the same surface: the angles agree up to a rotation.
  EXPECT_LT(test::maxAngleDeviation(reference.map.uv.col(0), conformal.map.uv.col(0)), 0.05);
}
