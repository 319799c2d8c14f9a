// Quality of the correspondence on phantom populations with a known answer (thesis §3.7.1,
// Table 3.1; calibration of errata E2). Each subject is given by an analytic parameterization
// like the one a distortion-minimizing method produces (the axial coordinate proportional to the
// meridian's arc length), so that the correspondence alone is tested. Every quality threshold
// has a control that the rigid stage must fail.

#include "Core/Random.h"
#include "Parameterization/CylindricalMap.h"
#include "Shape/Correspondence.h"
#include "Spline/CylindricalSurface.h"
#include "TestSupport.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <vector>

using namespace tubular;
using namespace tubular::shape;

namespace
{

constexpr double kLength = 60.0, kRadius = 10.0, kDiskHeight = 5.0, kDiskWidth = 2.5;

double diskProfile(double z, double centre)
{
  return kRadius + kDiskHeight * std::exp(-std::pow((z - centre) / kDiskWidth, 2));
}

// A surface of revolution along z with profile r(z), z in [0, L], its axial parameter
// proportional to the meridian's arc length (or, with `knee`, piecewise so that height `knee`
// lands at h / 2: the ideal correspondence of the disks).
struct Revolution
{
  std::function<double(double)> profile;
  std::vector<double> arc; // arc length at z = L * m / (n - 1)
  double knee = -1.0;

  explicit Revolution(std::function<double(double)> r, double kneeHeight = -1.0)
      : profile(std::move(r)), knee(kneeHeight)
  {
    const int n = 4001;
    arc.assign(n, 0.0);
    for (int m = 1; m < n; ++m)
    {
      const double z0 = kLength * (m - 1) / (n - 1), z1 = kLength * m / (n - 1);
      arc[m] = arc[m - 1] + std::hypot(z1 - z0, profile(z1) - profile(z0));
    }
  }
  double arcAt(double z) const
  {
    const double t = std::clamp(z / kLength, 0.0, 1.0) * (arc.size() - 1);
    const size_t m = std::min(arc.size() - 2, static_cast<size_t>(t));
    return arc[m] + (t - m) * (arc[m + 1] - arc[m]);
  }
  // The height z whose parameter is u1 (of h).
  double heightOf(double u1, double h) const
  {
    double s;
    if (knee < 0.0)
    {
      s = arc.back() * u1 / h;
    }
    else
    {
      const double sk = arcAt(knee);
      s = u1 <= h / 2 ? sk * u1 / (h / 2) : sk + (arc.back() - sk) * (u1 - h / 2) / (h / 2);
    }
    // Invert the arc-length table.
    const auto it = std::lower_bound(arc.begin(), arc.end(), s);
    const size_t m = std::clamp<size_t>(it - arc.begin(), 1, arc.size() - 1);
    const double t = (s - arc[m - 1]) / std::max(1e-300, arc[m] - arc[m - 1]);
    return kLength * (m - 1 + std::clamp(t, 0.0, 1.0)) / (arc.size() - 1);
  }
  double parameterOf(double z, double h) const { return h * arcAt(z) / arc.back(); }
};

CorrespondenceSubject subjectOf(const Revolution& shape, double h, double seamAngle)
{
  const auto samples = spline::uniformParameterSamples(10000, h);
  Eigen::Matrix<double, Eigen::Dynamic, 3> points(samples.rows(), 3);
  for (Eigen::Index k = 0; k < samples.rows(); ++k)
  {
    const double z = shape.heightOf(samples(k, 1), h);
    const double r = shape.profile(z), a = samples(k, 0) + seamAngle;
    points.row(k) << r * std::cos(a), r * std::sin(a), z;
  }
  CorrespondenceSubject s;
  s.surface = spline::fitCylindricalSurface(samples, points, 16, spline::alongKnotCount(16, h), h);
  return s;
}

// The inverse of the normalized arc length of a closed planar curve c(t), t in [0, 2 pi): the
// curve parameter at arc-length fraction u / 2 pi, as a distortion-minimizing map places it.
struct ArcLength
{
  std::vector<double> arc; // at t = 2 pi m / (n - 1)
  explicit ArcLength(const std::function<Eigen::Vector2d(double)>& c)
  {
    const int n = 4001;
    arc.assign(n, 0.0);
    for (int m = 1; m < n; ++m)
    {
      arc[m] = arc[m - 1] + (c(kTwoPi * m / (n - 1)) - c(kTwoPi * (m - 1) / (n - 1))).norm();
    }
  }
  double parameterAt(double u) const
  {
    const double s = arc.back() * wrapAngle(u) / kTwoPi;
    const auto it = std::lower_bound(arc.begin(), arc.end(), s);
    const size_t m = std::clamp<size_t>(it - arc.begin(), 1, arc.size() - 1);
    const double t = (s - arc[m - 1]) / std::max(1e-300, arc[m] - arc[m - 1]);
    return kTwoPi * (m - 1 + std::clamp(t, 0.0, 1.0)) / (arc.size() - 1);
  }
};

// The populations of Table 3.1 come with their ends known (the disks' tubes are symmetric, so
// either order fits them alike): the end order is not part of what these tests measure.
void knownEnds(std::vector<CorrespondenceSubject>& subjects)
{
  for (auto& s : subjects)
  {
    s.orientationFixed = true;
  }
}

struct PopulationResult
{
  double ideal = 0.0, rigid = 0.0, final = 0.0;
};

// Ideal (rigid stage on the intuitive correspondence), rigid and non-rigid description lengths.
PopulationResult describe(std::vector<CorrespondenceSubject> subjects,
                          std::vector<CorrespondenceSubject> ideal,
                          const CorrespondenceSettings& settings, int np);

double firstModeShare(const CorrespondenceResult& result,
                      const std::vector<CorrespondenceSubject>& subjects,
                      const CorrespondenceSettings& settings, int landmarks)
{
  const LandmarkGrid grid = landmarkGrid(landmarks, subjects.front().surface.length);
  const auto& state = result.final();
  const auto g = stateGrid(state, grid.length);
  const std::vector<CorrespondenceSubject> used = subjectsAsUsed(subjects, state);
  CorrespondenceObjective f(used, grid, g ? &*g : nullptr, g ? &*g : nullptr, settings, 0);
  const Eigen::VectorXd variances = modeVariances(f.landmarks(state.poses, state.global));
  return variances(0) / variances.sum();
}

double finalDescriptionLength(const CorrespondenceResult& result,
                              const std::vector<CorrespondenceSubject>& subjects,
                              const CorrespondenceSettings& settings, int landmarks)
{
  const LandmarkGrid grid = landmarkGrid(landmarks, subjects.front().surface.length);
  const auto& state = result.final();
  const auto g = stateGrid(state, grid.length);
  const std::vector<CorrespondenceSubject> used = subjectsAsUsed(subjects, state);
  CorrespondenceObjective f(used, grid, g ? &*g : nullptr, g ? &*g : nullptr, settings, 0);
  return f.descriptionLength(state.poses, state.global);
}

// Standard deviation over subjects of the common-domain axial coordinate that lands on each
// subject's disk centre (its own parameter u1*), at angle 0.
double diskParameterSpread(const CorrespondenceResult& result,
                           const std::vector<double>& ownParameters, double h)
{
  const int n = 2001;
  LandmarkGrid column;
  column.around = 1;
  column.along = n;
  column.length = h;
  column.parameters.resize(n, 2);
  for (int j = 0; j < n; ++j)
  {
    column.parameters.row(j) << 0.0, h * j / (n - 1);
  }
  std::vector<double> found;
  for (size_t i = 0; i < ownParameters.size(); ++i)
  {
    const auto mapped = subjectParameters(result.final(), static_cast<int>(i), column);
    int best = 0;
    for (int j = 0; j < n; ++j)
    {
      if (std::abs(mapped(j, 1) - ownParameters[i]) < std::abs(mapped(best, 1) - ownParameters[i]))
      {
        best = j;
      }
    }
    found.push_back(column.parameters(best, 1));
  }
  double mean = 0.0, square = 0.0;
  for (double u : found)
  {
    mean += u / found.size();
  }
  for (double u : found)
  {
    square += (u - mean) * (u - mean) / (found.size() - 1);
  }
  return std::sqrt(square);
}

PopulationResult describe(std::vector<CorrespondenceSubject> subjects,
                          std::vector<CorrespondenceSubject> ideal,
                          const CorrespondenceSettings& settings, int np)
{
  prepareSubjects(subjects);
  prepareSubjects(ideal);
  knownEnds(subjects);
  knownEnds(ideal);
  CorrespondenceSettings rigidOnly = settings;
  rigidOnly.levels = 0;
  PopulationResult r;
  r.ideal = finalDescriptionLength(optimizeCorrespondence(ideal, rigidOnly), ideal, settings, np);
  const CorrespondenceResult result = optimizeCorrespondence(subjects, settings);
  CorrespondenceResult rigid = result;
  rigid.states.resize(1);
  r.rigid = finalDescriptionLength(rigid, subjects, settings, np);
  r.final = finalDescriptionLength(result, subjects, settings, np);
  return r;
}

} // namespace

TEST(CorrespondenceQuality, DisksOnATubeAreBroughtIntoCorrespondence)
{
  const double h = kTwoPi;
  const int count = 30;
  Random random(2024);
  std::vector<CorrespondenceSubject> subjects, ideal;
  std::vector<double> own;
  for (int i = 0; i < count; ++i)
  {
    const double centre = random.uniform(20.0, 40.0);
    const double seam = random.uniform(0.0, kTwoPi);
    const auto profile = [centre](double z) { return diskProfile(z, centre); };
    const Revolution parameterized(profile), intuitive(profile, centre);
    subjects.push_back(subjectOf(parameterized, h, seam));
    ideal.push_back(subjectOf(intuitive, h, seam));
    own.push_back(parameterized.parameterOf(centre, h));
  }
  prepareSubjects(subjects);
  prepareSubjects(ideal);
  knownEnds(subjects);
  knownEnds(ideal);
  CorrespondenceSettings settings;
  settings.threads = 2;
  CorrespondenceSettings rigidOnly = settings;
  rigidOnly.levels = 0;
  const int np = 4000;
  const CorrespondenceResult idealResult = optimizeCorrespondence(ideal, rigidOnly);
  const double muIdeal = finalDescriptionLength(idealResult, ideal, settings, np);

  const CorrespondenceResult result = optimizeCorrespondence(subjects, settings);
  CorrespondenceResult rigid = result;
  rigid.states.resize(1);
  const double muRigid = finalDescriptionLength(rigid, subjects, settings, np);
  const double muFinal = finalDescriptionLength(result, subjects, settings, np);
  const double shareRigid = firstModeShare(rigid, subjects, settings, np);
  const double shareFinal = firstModeShare(result, subjects, settings, np);
  const double spreadRigid = diskParameterSpread(rigid, own, h);
  const double spreadFinal = diskParameterSpread(result, own, h);
  for (const auto& stage : result.stages)
  {
    std::cout << stage.name << ": mu " << stage.descriptionLengthBefore << " -> "
              << stage.descriptionLength << ", " << stage.iterations << " iterations, "
              << stage.evaluations << " evaluations, " << stage.seconds << " s, min det J "
              << stage.minimumDeterminant << ", stretch " << stage.meanStretchBefore << " -> "
              << stage.meanStretch << " (" << stage.stop << ")\n";
  }
  std::cout << "mu ideal " << muIdeal << ", rigid " << muRigid << ", final " << muFinal
            << "; first mode " << shareRigid << " -> " << shareFinal << "; disk parameter spread "
            << spreadRigid << " -> " << spreadFinal
            << (result.note.empty() ? "" : "; " + result.note) << "\n";
  // The control: the rigid correspondence spreads the disk over several modes.
  EXPECT_LE(shareRigid, 0.80);
  EXPECT_GE(muRigid, 2.0 * muIdeal);
  // The non-rigid stage puts the disks at one place of the domain.
  EXPECT_GE(shareFinal, 0.90);
  EXPECT_LE(muFinal, std::min(1.3 * muIdeal, 0.5 * muRigid));
  EXPECT_LE(spreadFinal, 0.25 * spreadRigid);
  // Errata E2: with the per-landmark cut-off, mu of one correspondence hardly depends on the
  // number of landmarks it is measured with.
  const double mu1000 = finalDescriptionLength(result, subjects, settings, 1000);
  EXPECT_NEAR(mu1000, muFinal, 0.5) << "n_p = 1000 against 4000";
}

TEST(CorrespondenceQuality, BeamsAndBentEllipticCylindersKeepTheirRigidQuality)
{
  // Regression guards (Table 3.1: the rigid stage is already near ideal for these): beams of
  // varying width and depth, and bent tubes of elliptic section of varying size and bend, each
  // parameterized by arc length around its section (like a distortion-minimizing map), the ideal
  // by the sections' own parameter (the affine correspondence).
  const double h = kTwoPi;
  CorrespondenceSettings settings;
  settings.threads = 2;
  settings.maxIterations = 200;
  for (const std::string population : {"beams", "bent elliptic cylinders"})
  {
    Random random(population.size());
    std::vector<CorrespondenceSubject> subjects, ideal;
    for (int i = 0; i < 16; ++i)
    {
      const double a = random.uniform(4.0, 8.0), b = random.uniform(3.0, 6.0);
      const double bend = population == "beams" ? 0.0 : random.uniform(0.0, 0.012);
      const double seam = random.uniform(0.0, kTwoPi);
      // Superellipse of exponent 6 (a beam with rounded edges) or an ellipse.
      const double p = population == "beams" ? 6.0 : 2.0;
      const auto section = [a, b, p](double t)
      {
        const double c = std::cos(t), s = std::sin(t);
        return Eigen::Vector2d(a * std::copysign(std::pow(std::abs(c), 2.0 / p), c),
                               b * std::copysign(std::pow(std::abs(s), 2.0 / p), s));
      };
      const auto point = [bend, section](double t, double u1, double h)
      {
        const double z = 60.0 * u1 / h;
        const Eigen::Vector2d q = section(t);
        return Eigen::Vector3d(q(0) + bend * z * z, q(1), z);
      };
      const ArcLength arc(section);
      subjects.push_back(test::fittedSubject(
          [&](double u0, double u1) { return point(arc.parameterAt(u0 + seam), u1, h); }, h));
      ideal.push_back(
          test::fittedSubject([&](double u0, double u1) { return point(u0 + seam, u1, h); }, h));
    }
    const PopulationResult r = describe(subjects, ideal, settings, 4000);
    std::cout << population << ": mu ideal " << r.ideal << ", rigid " << r.rigid << ", non-rigid "
              << r.final << "\n";
    EXPECT_LE(r.final, r.rigid + 0.05) << population;
    EXPECT_LE(r.final, 1.3 * r.ideal) << population;
  }
}

TEST(CorrespondenceQuality, FoldSafeguardHoldsWithWeakRegularization)
{
  // alpha_rho = 0.05, a quarter of the default: the maps stay one-to-one (errata E5), checked on
  // a grid twice as dense as the safeguard's own. Tubes of 40 to 80 mm, each with a tall disk
  // and a low one, in one order on half of them and in the other order on the rest: mu pulls
  // the maps hard (and, unguarded, into folds: the control below).
  const double h = kTwoPi;
  Random random(77);
  std::vector<CorrespondenceSubject> subjects;
  for (int i = 0; i < 12; ++i)
  {
    const double length = random.uniform(40.0, 80.0), seam = random.uniform(0.0, kTwoPi);
    const double tall = (i % 2 ? 0.3 : 0.7) * length, low = (i % 2 ? 0.7 : 0.3) * length;
    subjects.push_back(test::fittedSubject(
        [&](double u0, double u1)
        {
          const double z = length * u1 / h;
          const double r = diskProfile(z, tall) + 0.4 * (diskProfile(z, low) - kRadius);
          return Eigen::Vector3d(r * std::cos(u0 + seam), r * std::sin(u0 + seam), z);
        },
        h));
  }
  prepareSubjects(subjects);
  knownEnds(subjects);
  CorrespondenceSettings settings;
  settings.threads = 2;
  settings.deformationWeight = 0.05;
  settings.maxIterations = 250;
  const CorrespondenceResult result = optimizeCorrespondence(subjects, settings);
  ASSERT_GE(result.states.size(), 2u);
  for (const auto& state : result.states)
  {
    const auto grid = stateGrid(state, h);
    if (!grid)
    {
      continue;
    }
    const LandmarkGrid landmarks = landmarkGrid(settings.landmarks << (2 * (state.level - 1)), h);
    for (size_t i = 0; i < state.poses.size(); ++i)
    {
      const double smallest = grid->minimumJacobianDeterminant(
          grid->expand(state.poses[i].deformation), 4 * landmarks.around, 4 * landmarks.along);
      EXPECT_GT(smallest, 0.0) << state.stage << ", subject " << i;
    }
    EXPECT_GT(grid->minimumJacobianDeterminant(grid->expand(state.global), 4 * landmarks.around,
                                               4 * landmarks.along),
              0.0);
  }
  for (const auto& stage : result.stages)
  {
    if (stage.name != "rigid")
    {
      EXPECT_GE(stage.minimumDeterminant, settings.minimumDeterminant) << stage.name;
    }
  }
  // The control: without the safeguard (and without the regularizer that only discourages
  // folds) the same optimization folds some map.
  CorrespondenceSettings unguarded = settings;
  unguarded.minimumDeterminant = -std::numeric_limits<double>::infinity();
  unguarded.deformationWeight = 0.0;
  unguarded.maxIterations = 1000;
  const CorrespondenceResult folded = optimizeCorrespondence(subjects, unguarded);
  double smallest = std::numeric_limits<double>::infinity();
  for (const auto& state : folded.states)
  {
    const auto grid = stateGrid(state, h);
    if (!grid)
    {
      continue;
    }
    const LandmarkGrid landmarks = landmarkGrid(settings.landmarks << (2 * (state.level - 1)), h);
    for (const auto& pose : state.poses)
    {
      smallest = std::min(smallest, grid->minimumJacobianDeterminant(grid->expand(pose.deformation),
                                                                     4 * landmarks.around,
                                                                     4 * landmarks.along));
    }
  }
  EXPECT_LE(smallest, 0.0) << "no map folded without the safeguard: the test shows nothing";
}
