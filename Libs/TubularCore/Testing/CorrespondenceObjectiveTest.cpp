// Gradients of the correspondence objectives against central differences, per parameter block
// (Eqs. 3.27 and 3.29 with errata E1, E8, E10), the symmetric stretch of the mean (Eq. 5.10) and
// the uniformity step (Eq. 5.13 with errata E11).

#include "Core/Random.h"
#include "Parameterization/CylindricalMap.h"
#include "Shape/Correspondence.h"
#include "Shape/Minimizer.h"
#include "Spline/CylindricalSurface.h"
#include "TestSupport.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

using namespace tubular;
using namespace tubular::shape;
using spline::ReparameterizationGrid;

namespace
{

using SurfaceFunction = std::function<Eigen::Vector3d(double angle, double axial)>;

spline::CylindricalSurface fitted(const SurfaceFunction& f, double h, int around)
{
  return test::fittedSubject(f, h, 3000, around).surface;
}

// Bent tubes with elliptic sections of varying size: a small generic population.
std::vector<CorrespondenceSubject> bentTubes(int count, double h, std::uint64_t seed)
{
  Random random(seed);
  std::vector<CorrespondenceSubject> subjects(count);
  for (auto& s : subjects)
  {
    const double a = random.uniform(3.0, 5.0), b = random.uniform(2.0, 3.0);
    const double bend = random.uniform(0.002, 0.01), length = random.uniform(40.0, 60.0);
    const double bump = random.uniform(0.0, 1.0);
    s.surface = fitted(
        [&](double u0, double u1)
        {
          const double z = length * u1 / h;
          const double r = 1.0 + 0.2 * bump * std::exp(-std::pow((u1 / h - 0.4) / 0.15, 2));
          return Eigen::Vector3d(r * a * std::cos(u0) + bend * z * z, r * b * std::sin(u0), z);
        },
        h, 8);
  }
  prepareSubjects(subjects);
  return subjects;
}

// max over the block of |analytic - central difference|, relative to the block's largest
// central difference; +infinity when the block has no gradient to check (all differences below
// 1e-8: a block whose analytic gradient were identically zero would otherwise pass).
double blockError(CorrespondenceObjective& f, const Eigen::VectorXd& x,
                  const std::vector<int>& indices)
{
  Eigen::VectorXd g;
  f(x, g);
  double worst = 0.0, scale = 0.0;
  const double step = 1e-6;
  for (int p : indices)
  {
    Eigen::VectorXd plus = x, minus = x, unused;
    plus(p) += step;
    minus(p) -= step;
    const double fd = (f(plus, unused) - f(minus, unused)) / (2.0 * step);
    worst = std::max(worst, std::abs(fd - g(p)));
    scale = std::max(scale, std::abs(fd));
  }
  return scale > 1e-8 ? worst / scale : std::numeric_limits<double>::infinity();
}

} // namespace

TEST(CorrespondenceObjective, GradientMatchesCentralDifferencesPerBlock)
{
  const double h = 10.0;
  const std::vector<CorrespondenceSubject> subjects = bentTubes(5, h, 7);
  const LandmarkGrid landmarks = landmarkGrid(120, h);
  const ReparameterizationGrid grid = ReparameterizationGrid::forLevel(1, h);
  CorrespondenceSettings settings;
  settings.threads = 2;
  const int all = CorrespondenceObjective::Rotation | CorrespondenceObjective::Translation |
                  CorrespondenceObjective::Angle | CorrespondenceObjective::Deformation |
                  CorrespondenceObjective::Global;
  // A generic point: deformations and rhobar non-zero, |q| != 1, parameter rotations that take
  // landmarks across the seam.
  Random random(99);
  std::vector<SubjectPose> poses(subjects.size());
  for (auto& pose : poses)
  {
    pose.quaternion = Eigen::Vector4d(1.0 + random.uniform(-0.3, 0.3), random.uniform(-0.3, 0.3),
                                      random.uniform(-0.3, 0.3), random.uniform(-0.3, 0.3));
    pose.translation =
        Eigen::Vector3d(random.uniform(-2, 2), random.uniform(-2, 2), random.uniform(-2, 2));
    pose.angle = random.uniform(5.5, 6.2);
    pose.deformation.resize(grid.parameterCount());
    for (int p = 0; p < grid.parameterCount(); ++p)
    {
      pose.deformation(p) =
          random.uniform(-0.15, 0.15) *
          (p < grid.angleParameterCount() ? grid.angleSpacing() : grid.axialSpacing());
    }
  }
  Eigen::VectorXd global(grid.parameterCount());
  for (int p = 0; p < grid.parameterCount(); ++p)
  {
    global(p) = random.uniform(-0.1, 0.1) *
                (p < grid.angleParameterCount() ? grid.angleSpacing() : grid.axialSpacing());
  }
  // The cut-off between the modes, so that modes lie on both sides of it.
  {
    CorrespondenceObjective probe(subjects, landmarks, &grid, &grid, settings, all);
    const Eigen::VectorXd variances =
        modeVariances(probe.landmarks(poses, global)) / landmarks.count();
    settings.cutoff = std::sqrt(variances(1) * variances(2));
    ASSERT_GT(settings.cutoff, 0.0) << variances.transpose();
  }
  CorrespondenceObjective f(subjects, landmarks, &grid, &grid, settings, all);
  f.setTranslationScale(7.0);
  f.setState(poses, global);
  const Eigen::VectorXd x = f.pack(poses, global);
  const DescriptionLength dl = descriptionLength(f.landmarks(poses, global), settings.cutoff);
  ASSERT_GT(dl.modesAboveCutoff, 0);
  ASSERT_LT(dl.modesAboveCutoff, 4);
  const int perSubject = 8 + grid.parameterCount();
  std::vector<int> rotation, translation, angle, deformation, rhobar;
  for (int i = 0; i < static_cast<int>(subjects.size()); ++i)
  {
    const int base = i * perSubject;
    for (int m = 0; m < 4; ++m)
    {
      rotation.push_back(base + m);
    }
    for (int m = 0; m < 3; ++m)
    {
      translation.push_back(base + 4 + m);
    }
    angle.push_back(base + 7);
    for (int m = 0; m < grid.parameterCount(); m += 3)
    {
      deformation.push_back(base + 8 + m);
    }
  }
  for (int m = 0; m < grid.parameterCount(); ++m)
  {
    rhobar.push_back(static_cast<int>(subjects.size()) * perSubject + m);
  }
  EXPECT_LT(blockError(f, x, rotation), 1e-5) << "rotation";
  EXPECT_LT(blockError(f, x, translation), 1e-5) << "translation";
  EXPECT_LT(blockError(f, x, angle), 1e-5) << "parameter rotation";
  EXPECT_LT(blockError(f, x, deformation), 1e-5) << "deformation";
  EXPECT_LT(blockError(f, x, rhobar), 1e-5) << "global reparameterization";
}

TEST(CorrespondenceObjective, FoldedMapsAreRejected)
{
  const double h = 10.0;
  const std::vector<CorrespondenceSubject> subjects = bentTubes(3, h, 2);
  const LandmarkGrid landmarks = landmarkGrid(120, h);
  const ReparameterizationGrid grid = ReparameterizationGrid::forLevel(1, h);
  CorrespondenceSettings settings;
  CorrespondenceObjective f(subjects, landmarks, &grid, nullptr, settings,
                            CorrespondenceObjective::Angle | CorrespondenceObjective::Deformation);
  std::vector<SubjectPose> poses(3);
  for (auto& pose : poses)
  {
    pose.deformation = Eigen::VectorXd::Zero(grid.parameterCount());
  }
  Eigen::VectorXd x = f.pack(poses, {}), g;
  EXPECT_TRUE(std::isfinite(f(x, g)));
  x(2) += 3.0 * grid.angleSpacing(); // one knot of the first subject pushed past its neighbours
  EXPECT_TRUE(std::isinf(f(x, g)));
}

TEST(GridStretch, IsOneForAnIsometryAndItsGradientMatchesDifferences)
{
  const double h = 8.0;
  const LandmarkGrid grid = landmarkGrid(400, h);
  // The unit cylinder of length h is the domain itself, up to the chords of the triangulation.
  Eigen::Matrix<double, Eigen::Dynamic, 3> points(grid.count(), 3);
  for (int k = 0; k < grid.count(); ++k)
  {
    const double u0 = grid.parameters(k, 0), u1 = grid.parameters(k, 1);
    points.row(k) << 3.0 * std::cos(u0), 3.0 * std::sin(u0), 3.0 * u1;
  }
  EXPECT_NEAR(gridStretch(grid, points), 1.0, 2e-3);
  // A stretched one is worse, and the gradient is the differences'.
  Random random(5);
  for (int k = 0; k < grid.count(); ++k)
  {
    points(k, 2) *= 1.0 + 0.5 * grid.parameters(k, 1) / h;
    points.row(k) += 0.05 * Eigen::RowVector3d(random.uniform(-1, 1), random.uniform(-1, 1),
                                               random.uniform(-1, 1));
  }
  Eigen::Matrix<double, Eigen::Dynamic, 3> gradient;
  const double value = gridStretch(grid, points, &gradient);
  EXPECT_GT(value, 1.01);
  double worst = 0.0;
  for (int k = 0; k < grid.count(); k += 7)
  {
    for (int c = 0; c < 3; ++c)
    {
      auto plus = points, minus = points;
      plus(k, c) += 1e-6;
      minus(k, c) -= 1e-6;
      const double fd = (gridStretch(grid, plus) - gridStretch(grid, minus)) / 2e-6;
      worst = std::max(worst, std::abs(fd - gradient(k, c)));
    }
  }
  EXPECT_LT(worst, 1e-6 * gradient.cwiseAbs().maxCoeff());
}

TEST(UniformSampling, LowersTheStretchOfTheMeanWithTheCalibratedWeight)
{
  // Errata E11's calibration shape: a surface of revolution 150 mm long, radius 12 -> 6 -> 12 mm,
  // h = 23.81, parameterized with the axial coordinate proportional to height (not uniform).
  const double h = 23.81;
  const SurfaceFunction revolution = [&](double u0, double u1)
  {
    const double z = 150.0 * u1 / h;
    const double r = 9.0 + 3.0 * std::cos(kTwoPi * z / 150.0);
    return Eigen::Vector3d(r * std::cos(u0), r * std::sin(u0), z);
  };
  std::vector<CorrespondenceSubject> subjects(3);
  for (auto& s : subjects)
  {
    s.surface = fitted(revolution, h, 16);
  }
  prepareSubjects(subjects);
  const LandmarkGrid landmarks = landmarkGrid(1000, h);
  const ReparameterizationGrid grid = ReparameterizationGrid::forLevel(1, h);
  const std::vector<SubjectPose> poses(3);
  const auto gain = [&](double weight)
  {
    CorrespondenceSettings settings;
    settings.uniformityWeight = weight;
    settings.threads = 2;
    UniformityObjective f(subjects, landmarks, nullptr, grid, poses, settings);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(grid.parameterCount());
    const double before = f.meanStretch(x);
    minimize(f, x);
    return before - f.meanStretch(x);
  };
  const double free = gain(0.0), calibrated = gain(1e-3), printed = gain(1e3);
  EXPECT_GT(free, 1e-3);
  EXPECT_GT(calibrated, 0.5 * free);
  // The control: the printed weight 10^3 freezes the step.
  EXPECT_LT(printed, 0.05 * free);
  // Its gradient is the differences'.
  CorrespondenceSettings settings;
  settings.threads = 2;
  UniformityObjective f(subjects, landmarks, nullptr, grid, poses, settings);
  Random random(1);
  Eigen::VectorXd x(grid.parameterCount()), g, unused;
  for (int p = 0; p < x.size(); ++p)
  {
    x(p) = random.uniform(-0.05, 0.05);
  }
  f(x, g);
  double worst = 0.0;
  for (int p = 0; p < x.size(); ++p)
  {
    Eigen::VectorXd plus = x, minus = x;
    plus(p) += 1e-6;
    minus(p) -= 1e-6;
    worst = std::max(worst, std::abs((f(plus, unused) - f(minus, unused)) / 2e-6 - g(p)));
  }
  EXPECT_LT(worst, 1e-5 * g.cwiseAbs().maxCoeff());
}
