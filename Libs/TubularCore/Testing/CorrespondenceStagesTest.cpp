// The stages of the correspondence never lose one another: the fold check looks at the same
// points at every level (so a map accepted at one level is accepted after its exact refinement
// to the next), a level that starts closer to a fold than the barrier runs with a lower one and
// says so, and a level that cannot proceed keeps the state before it and names itself.

#include "Core/Errors.h"
#include "Core/Random.h"
#include "Parameterization/CylindricalMap.h"
#include "Shape/Correspondence.h"
#include "Spline/CylindricalSurface.h"
#include "Spline/Reparameterization.h"
#include "TestSupport.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace tubular;
using namespace tubular::shape;
using spline::ReparameterizationGrid;

namespace
{

std::vector<CorrespondenceSubject> ellipticTubes(int count, double h, std::uint64_t seed)
{
  Random random(seed);
  std::vector<CorrespondenceSubject> subjects;
  for (int i = 0; i < count; ++i)
  {
    const double a = random.uniform(3.0, 5.0), b = random.uniform(2.0, 3.0);
    const double length = random.uniform(40.0, 60.0), where = random.uniform(0.3, 0.6);
    subjects.push_back(test::fittedSubject(
        [&](double u0, double u1)
        {
          const double t = u1 / h, r = 1.0 + 0.3 * std::exp(-std::pow((t - where) / 0.1, 2));
          return Eigen::Vector3d(r * a * std::cos(u0) + 0.01 * length * length * t * t,
                                 r * b * std::sin(u0), length * t);
        },
        h, 3000, 8));
    subjects.back().orientationFixed = true;
  }
  prepareSubjects(subjects);
  return subjects;
}

// Quick settings for five small tubes.
CorrespondenceSettings quick(int levels, int landmarks, int iterations)
{
  CorrespondenceSettings settings;
  settings.levels = levels;
  settings.landmarks = landmarks;
  settings.rigidLandmarks = 300;
  settings.maxIterations = iterations;
  settings.threads = 2;
  return settings;
}

double smallestOn(const ReparameterizationGrid& grid, const Eigen::VectorXd& parameters, int around,
                  int along)
{
  return grid.minimumJacobianDeterminant(grid.expand(parameters), around, along);
}

} // namespace

TEST(FoldCheck, SeesTheSamePointsAtEveryLevel)
{
  const double h = 11.3;
  CorrespondenceSettings settings; // three levels
  const FoldCheckGrid check = foldCheckGrid(settings, h);
  const ReparameterizationGrid level1 = ReparameterizationGrid::forLevel(1, h);
  const ReparameterizationGrid level2 = level1.refined();
  // A random map of level 1 scaled so that it comes within 0.06 of a fold on the check grid.
  Random random(8);
  Eigen::VectorXd direction(level1.parameterCount());
  for (int p = 0; p < direction.size(); ++p)
  {
    direction(p) =
        random.uniform(-1.0, 1.0) *
        (p < level1.angleParameterCount() ? level1.angleSpacing() : level1.axialSpacing());
  }
  double low = 0.0, high = 2.0;
  for (int step = 0; step < 60; ++step)
  {
    const double mid = 0.5 * (low + high);
    (smallestOn(level1, mid * direction, check.around, check.along) > 0.06 ? low : high) = mid;
  }
  const Eigen::VectorXd map = low * direction;
  const double before = smallestOn(level1, map, check.around, check.along);
  ASSERT_NEAR(before, 0.06, 1e-6);
  // Refined (exactly) to level 2 and looked at on the same points: the same smallest det J.
  EXPECT_NEAR(smallestOn(level2, level1.refine(map), check.around, check.along), before, 1e-12);
  // The control: check points tied to each level's landmark grid see the same map closer to a
  // fold at level 2 than at level 1 (the start of level 2 then lay below a barrier that level 1
  // had kept).
  const LandmarkGrid landmarks1 = landmarkGrid(settings.landmarks, h);
  const LandmarkGrid landmarks2 = landmarkGrid(4 * settings.landmarks, h);
  const double tied1 = smallestOn(level1, map, 2 * landmarks1.around, 2 * landmarks1.along);
  const double tied2 =
      smallestOn(level2, level1.refine(map), 2 * landmarks2.around, 2 * landmarks2.along);
  EXPECT_LT(tied2, tied1 - 1e-4);
}

TEST(CorrespondenceStages, ALevelThatStartsBelowTheBarrierRunsWithALowerOneAndSaysSo)
{
  const double h = 10.0;
  const std::vector<CorrespondenceSubject> subjects = ellipticTubes(5, h, 3);
  CorrespondenceSettings settings = quick(2, 100, 40);
  settings.minimumDeterminant = 1.2; // above the identity's det J = 1
  const CorrespondenceResult result = optimizeCorrespondence(subjects, settings);
  ASSERT_EQ(result.states.size(), 3u) << result.note;
  EXPECT_EQ(result.final().stage, "level-2");
  ASSERT_GE(result.warnings.size(), 2u);
  EXPECT_NE(result.warnings[0].find("level-1 starts at det J = 1.0000"), std::string::npos)
      << result.warnings[0];
  for (const StageReport& stage : result.stages)
  {
    if (stage.name != "rigid")
    {
      EXPECT_LT(stage.barrier, 1.0) << stage.name;
      EXPECT_GE(stage.minimumDeterminant, stage.barrier) << stage.name;
      EXPECT_FALSE(stage.failed) << stage.name;
    }
  }
}

TEST(CorrespondenceStages, ALevelThatCannotProceedKeepsTheStateBeforeItAndNamesItself)
{
  const double h = 10.0;
  const std::vector<CorrespondenceSubject> subjects = ellipticTubes(5, h, 4);
  CorrespondenceSettings settings = quick(3, 60, 30);
  // Level 2 fails as a solver does that meets a non-finite objective.
  settings.progress = [](double, const std::string& stage)
  {
    if (stage == "correspondence: level 2")
    {
      throw SolverError("the objective is not finite at the starting point");
    }
  };
  const CorrespondenceResult result = optimizeCorrespondence(subjects, settings);
  EXPECT_FALSE(result.cancelled);
  ASSERT_EQ(result.states.size(), 2u);
  EXPECT_EQ(result.final().stage, "level-1");
  ASSERT_EQ(result.stages.size(), 3u) << "level 3 does not start after level 2 failed";
  EXPECT_TRUE(result.stages[2].failed);
  EXPECT_EQ(result.stages[2].name, "level-2");
  EXPECT_NE(result.stages[2].stop.find("not finite"), std::string::npos);
  ASSERT_FALSE(result.warnings.empty());
  EXPECT_NE(result.warnings.back().find("level-2 could not proceed"), std::string::npos)
      << result.warnings.back();
  EXPECT_NE(result.warnings.back().find("the model uses level-1"), std::string::npos);
}
