#include "Parameterization/StretchCylindrical.h"
#include "Core/Errors.h"
#include "Mesh/TubePreparation.h"
#include "Parameterization/ProgressiveMesh.h"
#include "Parameterization/TubeParameterization.h"
#include "Phantoms/DefectPhantoms.h"
#include "Phantoms/TubePhantoms.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

using namespace tubular;

namespace
{

TubeParameterization mapWith(const TriangleMesh& mesh, ParameterizationMethod method,
                             TubeParameterizationOptions options = {})
{
  options.method = method;
  options.preparation.openClosedSurface = true;
  return parameterizeTube(mesh, options);
}

std::vector<std::pair<std::string, TriangleMesh>> everyPhantom()
{
  phantoms::ColonSpec colon;
  colon.vertexCount = 12000;
  return {{"cylinder", phantoms::openCylinder(2.0, 12.0, 32, 60)},
          {"annulus", phantoms::planarAnnulus(1.0, 3.0, 64, 17)},
          {"cone", phantoms::coneFrustum(2.0, 1.0, 10.0, 40, 50)},
          {"swollen", phantoms::swollenTube(1.0, 4.0, 20.0, 48, 120)},
          {"vessel", phantoms::curvedVessel(3.0, 40.0, 40, 120)},
          {"colon", phantoms::colonPhantom(colon).mesh},
          {"bone", phantoms::boneLikeSurface(120.0, 8000)}};
}

std::string refusal(const TriangleMesh& mesh, ParameterizationMethod method)
{
  try
  {
    TubeParameterizationOptions options;
    options.method = method;
    parameterizeTube(mesh, options);
  }
  catch (const Error& error)
  {
    return error.what();
  }
  return "";
}

} // namespace

TEST(StretchCylindrical, CylinderIsMappedIsometricallyOntoLengthLOverR)
{
  const double r = 2.0, L = 20.0;
  const TubeParameterization result =
      mapWith(phantoms::openCylinder(r, L, 48, 120), ParameterizationMethod::Stretch);
  EXPECT_EQ(result.map.method, "stretch");
  EXPECT_LE(result.distortion.totalStretch, 1.005);
  EXPECT_NEAR(result.map.length, L / r, 0.01 * L / r);
  EXPECT_TRUE(result.distortion.flippedFaces.empty());
}

TEST(StretchCylindrical, BalancesAreaWhereTheConformalMapCannot)
{
  // Radius 1 -> 4 -> 1 along the tube.
  const TriangleMesh tube = phantoms::swollenTube(1.0, 4.0, 20.0, 64, 160);
  const TubeParameterization stretch = mapWith(tube, ParameterizationMethod::Stretch);
  const TubeParameterization conformal = mapWith(tube, ParameterizationMethod::Conformal);
  EXPECT_LE(stretch.distortion.totalArea, 1.2);
  EXPECT_GE(conformal.distortion.totalArea - 1.0, 2.0 * (stretch.distortion.totalArea - 1.0));
  EXPECT_TRUE(stretch.distortion.flippedFaces.empty());
}

TEST(StretchCylindrical, ReachesTheQualityOfAMuchLongerOptimization)
{
  phantoms::ColonSpec spec;
  spec.vertexCount = 15000;
  const TriangleMesh colon = phantoms::colonPhantom(spec).mesh;
  const TubeParameterization standard = mapWith(colon, ParameterizationMethod::Stretch);
  TubeParameterizationOptions thorough;
  thorough.stretch.growthFactor = std::pow(1.1, 0.1); // ten times the sweeps
  thorough.stretch.tolerance = 1e-5;                  // a tolerance 100 times tighter
  thorough.stretch.maximumSweepsPerLevel = 300;
  const TubeParameterization reference = mapWith(colon, ParameterizationMethod::Stretch, thorough);
  EXPECT_GT(reference.stretchStatistics.sweeps, 5 * standard.stretchStatistics.sweeps);
  EXPECT_LE(standard.distortion.totalStretch, 1.01 * reference.distortion.totalStretch);
  EXPECT_TRUE(standard.distortion.flippedFaces.empty());
  EXPECT_TRUE(reference.distortion.flippedFaces.empty());
}

TEST(StretchCylindrical, NoPhantomGetsAFlippedTriangle)
{
  for (const auto& [name, mesh] : everyPhantom())
  {
    const TubeParameterization result = mapWith(mesh, ParameterizationMethod::Stretch);
    EXPECT_TRUE(result.distortion.flippedFaces.empty()) << name;
    EXPECT_TRUE(result.distortion.degenerateFaces.empty()) << name;
    EXPECT_LT(result.distortion.totalStretch, 1.1) << name;
  }
}

TEST(StretchCylindrical, IsDeterministic)
{
  const TriangleMesh vessel = phantoms::curvedVessel(3.0, 40.0, 40, 120);
  const TubeParameterization a = mapWith(vessel, ParameterizationMethod::Stretch);
  const TubeParameterization b = mapWith(vessel, ParameterizationMethod::Stretch);
  EXPECT_EQ(a.map.length, b.map.length);
  EXPECT_EQ(a.map.uv, b.map.uv);
}

TEST(ProgressiveMesh, BaseMeshOfEveryPhantomHasThreeVerticesOnEachEnd)
{
  for (const auto& [name, mesh] : everyPhantom())
  {
    TubePreparationOptions options;
    options.openClosedSurface = true;
    const PreparedTube tube = prepareTube(mesh, options);
    const ProgressiveMesh pm = buildProgressiveMesh(tube.mesh, tube.ends);
    ASSERT_EQ(pm.baseVertices.size(), 6u) << name;
    const std::set<int> first(tube.ends.first.begin(), tube.ends.first.end());
    const std::set<int> second(tube.ends.second.begin(), tube.ends.second.end());
    int onFirst = 0, onSecond = 0;
    for (int v : pm.baseVertices)
    {
      onFirst += first.count(v);
      onSecond += second.count(v);
    }
    EXPECT_EQ(onFirst, 3) << name;
    EXPECT_EQ(onSecond, 3) << name;
    EXPECT_EQ(pm.splits.size(), static_cast<size_t>(tube.mesh.vertexCount() - 6)) << name;
    int baseFaces = 0;
    for (char alive : pm.baseFaceAlive)
    {
      baseFaces += alive;
    }
    EXPECT_EQ(baseFaces, 6) << name;
  }
}

TEST(StretchCylindrical, RefusesEachKindOfBadInputNamingItsDefect)
{
  // The defects as the phantoms build them, not as another method words them.
  const std::pair<TriangleMesh, std::string> cases[] = {
      {phantoms::cylinderWithSideHole(),
       "3 boundary loops (16, 16, 6 edges); a tube has exactly 2"},
      {phantoms::torusWithTwoHoles(), "genus 1"},
      {phantoms::cylinderWithFin(), "non-manifold edge"},
      {phantoms::twoCylinders(), "2 separate components"},
      {phantoms::boneLikeSurface(100.0, 2000), "closed surface without boundary"},
  };
  for (const auto& [bad, phrase] : cases)
  {
    const std::string message = refusal(bad, ParameterizationMethod::Stretch);
    EXPECT_NE(message.find(phrase), std::string::npos) << message;
  }
}

TEST(StretchCylindrical, ReportsProgressPerLevel)
{
  std::vector<std::string> stages;
  TubeParameterizationOptions options;
  options.progress = [&](double, const std::string& stage)
  {
    if (stages.empty() || stages.back() != stage)
    {
      stages.push_back(stage);
    }
  };
  mapWith(phantoms::curvedVessel(3.0, 40.0, 40, 120), ParameterizationMethod::Stretch, options);
  int levels = 0;
  for (const auto& stage : stages)
  {
    levels += stage.find("embedding level of") != std::string::npos;
  }
  EXPECT_GE(levels, 10);
}
