// Which end comes first: a subject's surface with its ends swapped (exact), the one-subject
// objective that the end-order decision optimizes (against a direct computation and central
// differences), and the decision itself on a population whose tubes look alike at both ends but
// for a small bump, half of them given the other way round and all in random poses.

#include "Core/Random.h"
#include "Parameterization/CylindricalMap.h"
#include "Shape/Correspondence.h"
#include "Shape/ShapeModel.h"
#include "Spline/CylindricalSurface.h"
#include "TestSupport.h"

#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

using namespace tubular;
using namespace tubular::shape;

namespace
{

// A tube bent in a plane symmetric about its middle, radius 8 mm, `length` mm long, with a bump
// of 2.5 mm at 20 % of its length from the first end and at angle 1 rad, in the pose (R, t);
// the parameter angle starts at `seam`.
CorrespondenceSubject bumpedTube(double length, double seam, const Eigen::Matrix3d& R,
                                 const Eigen::Vector3d& t, double h)
{
  const double bend = 0.6, bendRadius = length / bend;
  const auto x = [&](double u0, double u1)
  {
    const double s = u1 / h, a = (s - 0.5) * bend;
    const Eigen::Vector3d c(bendRadius * (1.0 - std::cos(a)), 0.0, bendRadius * std::sin(a));
    const Eigen::Vector3d tangent(std::sin(a), 0.0, std::cos(a));
    const Eigen::Vector3d normal(std::cos(a), 0.0, -std::sin(a));
    const Eigen::Vector3d binormal = tangent.cross(normal);
    const double theta = u0 + seam;
    const double around = 8.0 * std::remainder(theta - 1.0, kTwoPi);
    const double along = length * (s - 0.2);
    const double r = 8.0 + 2.5 * std::exp(-(around * around + along * along) / 32.0);
    return Eigen::Vector3d(R * (c + r * (std::cos(theta) * normal + std::sin(theta) * binormal)) +
                           t);
  };
  return test::fittedSubject(x, h);
}

Eigen::Matrix3d randomRotation(Random& random)
{
  return Eigen::Quaterniond(random.gaussian(), random.gaussian(), random.gaussian(),
                            random.gaussian())
      .normalized()
      .toRotationMatrix();
}

} // namespace

TEST(ReversedSurface, IsTheSurfaceWithItsEndsSwappedExactly)
{
  const double h = 14.0;
  Random random(3);
  const CorrespondenceSubject s =
      bumpedTube(110.0, 0.4, randomRotation(random), Eigen::Vector3d(3, -2, 5), h);
  const spline::CylindricalSurface r = reversedSurface(s.surface);
  double worst = 0.0;
  for (int k = 0; k < 500; ++k)
  {
    const double u0 = random.uniform(0.0, kTwoPi), u1 = random.uniform(0.0, h);
    worst = std::max(worst, (r.point(u0, u1) - s.surface.point(-u0, h - u1)).norm());
  }
  EXPECT_LT(worst, 1e-9) << "mm";
  const spline::CylindricalSurface twice = reversedSurface(r);
  EXPECT_EQ((twice.control - s.surface.control).norm(), 0.0);
}

TEST(SubjectPoseObjective, EqualsThePopulationsDescriptionLengthAndItsGradientTheDifferences)
{
  const double h = 14.0;
  Random random(5);
  std::vector<CorrespondenceSubject> subjects;
  for (int i = 0; i < 6; ++i)
  {
    subjects.push_back(bumpedTube(random.uniform(100, 130), random.uniform(0, 6),
                                  randomRotation(random), Eigen::Vector3d::Zero(), h));
  }
  prepareSubjects(subjects);
  const LandmarkGrid landmarks = landmarkGrid(300, h);
  const spline::ReparameterizationGrid grid = spline::ReparameterizationGrid::forLevel(1, h);
  CorrespondenceSettings settings;
  settings.cutoff = 0.5;
  std::vector<SubjectPose> poses(subjects.size());
  for (auto& pose : poses)
  {
    pose.deformation = Eigen::VectorXd::Zero(grid.parameterCount());
  }
  CorrespondenceObjective all(subjects, landmarks, &grid, nullptr, settings,
                              CorrespondenceObjective::Rotation);
  const LandmarkMatrix X = all.landmarks(poses, Eigen::VectorXd());
  const int i = 2;
  SubjectPoseObjective f(X, i, subjects[i], landmarks, settings, 40.0, &grid);
  // A generic pose: |q| != 1, a translation, a parameter rotation and a deformation.
  SubjectPose pose;
  pose.quaternion = Eigen::Vector4d(0.9, 0.2, -0.3, 0.1);
  pose.translation = Eigen::Vector3d(2.0, -1.0, 4.0);
  pose.angle = 0.7;
  pose.deformation = Eigen::VectorXd::NullaryExpr(grid.parameterCount(),
                                                  [&] { return random.uniform(-0.05, 0.05); });
  const Eigen::VectorXd x = f.pack(pose);
  Eigen::VectorXd g;
  const double value = f(x, g);
  // The same value computed from scratch: mu of X with column i replaced, plus the penalties.
  LandmarkMatrix Y = X;
  Y.col(i) = f.landmarks(pose);
  const int ns = static_cast<int>(subjects.size());
  const double norm = pose.quaternion.norm();
  const double direct = descriptionLength(Y, settings.cutoff).value +
                        settings.rotationPenalty / ns * (1 - norm) * (1 - norm) +
                        settings.deformationWeight / ns * grid.dirichletEnergy(pose.deformation);
  EXPECT_NEAR(value, direct, 1e-9 * std::abs(direct));
  // Each block's gradient against central differences, and no block that is all zero.
  const auto check = [&](int first, int count, const char* name)
  {
    double worst = 0.0, scale = 0.0;
    for (int p = first; p < first + count; ++p)
    {
      Eigen::VectorXd plus = x, minus = x, unused;
      plus(p) += 1e-6;
      minus(p) -= 1e-6;
      const double fd = (f(plus, unused) - f(minus, unused)) / 2e-6;
      worst = std::max(worst, std::abs(fd - g(p)));
      scale = std::max(scale, std::abs(fd));
    }
    EXPECT_GT(scale, 1e-6) << name << ": the block has no gradient to check";
    EXPECT_LT(worst, 1e-5 * scale) << name;
  };
  check(0, 4, "rotation");
  check(4, 3, "translation");
  check(7, 1, "angle");
  check(8, grid.parameterCount(), "deformation");
}

TEST(CorrespondenceOrientation, EveryEndOrderIsFoundOnTubesThatDifferOnlyByABump)
{
  // 10 tubes of 100-130 mm, symmetric but for a bump near their first end, in random poses;
  // subjects 1, 3, 4, 7 and 8 are given with their ends swapped.
  const double h = 14.0;
  Random random(17);
  std::vector<CorrespondenceSubject> subjects;
  const std::vector<bool> given = {false, true, false, true, true, false, false, true, true, false};
  for (size_t i = 0; i < given.size(); ++i)
  {
    const Eigen::Vector3d t(random.uniform(-30, 30), random.uniform(-30, 30),
                            random.uniform(-30, 30));
    CorrespondenceSubject s = bumpedTube(random.uniform(100, 130), random.uniform(0, kTwoPi),
                                         randomRotation(random), t, h);
    if (given[i])
    {
      s.surface = reversedSurface(s.surface);
    }
    subjects.push_back(s);
  }
  prepareSubjects(subjects);
  CorrespondenceSettings settings;
  settings.levels = 1;
  settings.maxIterations = 300;
  settings.threads = 2;
  const CorrespondenceResult result = optimizeCorrespondence(subjects, settings);
  ASSERT_EQ(result.orientations.size(), given.size());
  // Turned round exactly where given the other way (or, all at once, exactly where not).
  const bool flip = result.orientations[0].reversed;
  for (size_t i = 0; i < given.size(); ++i)
  {
    EXPECT_EQ(result.orientations[i].reversed, given[i] != flip) << "subject " << i;
    EXPECT_TRUE(result.orientations[i].clear)
        << "subject " << i << " margin " << result.orientations[i].margin;
    EXPECT_EQ(result.final().isReversed(static_cast<int>(i)), result.orientations[i].reversed);
  }
  // The subjects' own first end wins on a tie (5 of 10 given reversed; the reference decides),
  // and the bumps meet: landmark positions of the bump's parameter agree across subjects.
  const LandmarkGrid grid = landmarkGrid(1000, h);
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  double spread = 0.0;
  for (size_t i = 0; i < given.size(); ++i)
  {
    const auto u = subjectParameters(result.final(), static_cast<int>(i), grid);
    // The bump's landmark: the one farthest from the centre of its ring.
    double best = -1.0;
    int at = 0;
    for (int k = 0; k < grid.count(); ++k)
    {
      const Eigen::Vector3d p = subjects[i].surface.point(u(k, 0), u(k, 1));
      Eigen::Vector3d ring = Eigen::Vector3d::Zero();
      for (int m = 0; m < 32; ++m)
      {
        ring += subjects[i].surface.point(kTwoPi * m / 32, u(k, 1)) / 32.0;
      }
      const double d = (p - ring).norm();
      if (d > best)
      {
        best = d;
        at = k;
      }
    }
    const Eigen::Vector3d landmark = grid.parameters.row(at).transpose().homogeneous();
    if (i == 0)
    {
      first = landmark;
    }
    spread = std::max(
        spread, std::hypot(std::remainder(landmark(0) - first(0), kTwoPi), landmark(1) - first(1)));
  }
  EXPECT_LT(spread, 0.5) << "the bumps' landmarks differ by this much in the model's parameters";
}
