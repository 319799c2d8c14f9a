// Model quality (Eqs. 3.37-3.40 as errata E23 says) on a population with two true modes.

#include "Statistics/ModelQuality.h"
#include "Core/Random.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace tubular;
using namespace tubular::stats;

namespace
{

// A tube along z, 60 mm long, of radius `radius`, bent in x by `bend` (mm at the middle), on an
// around x along grid (closed around).
TriangleMesh bentTube(double radius, double bend, int around, int along)
{
  TriangleMesh m;
  m.V.resize(around * along, 3);
  for (int j = 0; j < along; ++j)
  {
    for (int i = 0; i < around; ++i)
    {
      const double theta = 2.0 * M_PI * i / around, t = static_cast<double>(j) / (along - 1);
      m.V.row(j * around + i) << radius * std::cos(theta) + bend * std::sin(M_PI * t),
          radius * std::sin(theta), 60.0 * t;
    }
  }
  m.F.resize(2 * around * (along - 1), 3);
  int f = 0;
  for (int j = 0; j + 1 < along; ++j)
  {
    for (int i = 0; i < around; ++i)
    {
      const int a = j * around + i, b = j * around + (i + 1) % around, c = a + around,
                d = b + around;
      m.F.row(f++) << a, b, d;
      m.F.row(f++) << a, d, c;
    }
  }
  return m;
}

} // namespace

TEST(ModelQuality, TwoTrueModesAreFoundAndGeneralizationFlattensAfterThem)
{
  Random random(7);
  QualityInput input;
  for (int s = 0; s < 20; ++s)
  {
    const double radius = 5.0 + 0.6 * random.gaussian(), bend = 3.0 * random.gaussian();
    TriangleMesh landmarks = bentTube(radius, bend, 16, 24);
    landmarks.V += Eigen::MatrixXd::NullaryExpr(landmarks.V.rows(), 3,
                                                [&] { return 0.05 * random.gaussian(); });
    input.landmarks.push_back(landmarks.V);
    input.faces = landmarks.F;
    input.surfaces.push_back(bentTube(radius, bend, 48, 72)); // the true, finer surface
  }
  QualitySettings settings;
  settings.maxModes = 6;
  settings.samples = 60;
  const std::vector<QualityRow> rows = modelQuality(input, settings);
  ASSERT_EQ(rows.size(), 6u);
  for (const QualityRow& r : rows)
  {
    std::cout << "m " << r.modes << ": C " << r.compactness << " (" << r.compactnessFraction
              << ") R " << r.reconstruction << " G " << r.generalization << " +- "
              << r.generalizationSe << " S " << r.specificity << "\n";
  }
  EXPECT_GE(rows[1].compactnessFraction, 0.98);
  EXPECT_GE(rows[0].generalization, 2.0 * rows[1].generalization);
  const double gain = rows[0].generalization - rows[1].generalization;
  for (size_t m = 2; m < rows.size(); ++m)
  {
    EXPECT_LE(rows[1].generalization - rows[m].generalization, 0.1 * gain) << "m = " << m + 1;
  }
  // Reconstruction never gets worse with more modes; compactness grows with its error.
  for (size_t m = 1; m < rows.size(); ++m)
  {
    EXPECT_LE(rows[m].reconstruction, rows[m - 1].reconstruction + 1e-3);
    EXPECT_GE(rows[m].compactness, rows[m - 1].compactness);
  }
  EXPECT_GT(rows[0].compactnessSe, 0.0);
  EXPECT_GT(rows[0].specificitySe, 0.0);
  // Seeded: the same figures again.
  EXPECT_EQ(modelQuality(input, settings)[2].specificity, rows[2].specificity);
}

TEST(ModelQuality, SurfaceDistanceOfAnOffsetCylinder)
{
  // A cylinder of radius 5 against one of radius 5.5: every point of the first lies 0.5 mm
  // from the second (up to the faceting of the finer mesh).
  const TriangleMesh inner = bentTube(5.0, 0.0, 64, 40), outer = bentTube(5.5, 0.0, 256, 40);
  EXPECT_NEAR(meanSurfaceDistance(inner, outer), 0.5, 0.005);
}

TEST(ModelQuality, OneRadiusModeGivesItsVariancePerLandmarkAndInstancesNearTheSubjects)
{
  // Straight tubes whose radius alone varies (SD 0.4 mm): one mode, and a radius change of dr
  // moves every landmark by dr, so the compactness per landmark is the radii's variance.
  Random random(21);
  QualityInput input;
  std::vector<double> radii;
  for (int s = 0; s < 16; ++s)
  {
    radii.push_back(6.0 + 0.4 * random.gaussian());
    const TriangleMesh landmarks = bentTube(radii.back(), 0.0, 16, 24);
    input.landmarks.push_back(landmarks.V);
    input.faces = landmarks.F;
    input.surfaces.push_back(bentTube(radii.back(), 0.0, 64, 72));
  }
  double mean = 0.0, variance = 0.0;
  for (double r : radii)
  {
    mean += r / radii.size();
  }
  for (double r : radii)
  {
    variance += (r - mean) * (r - mean) / (radii.size() - 1);
  }
  QualitySettings settings;
  settings.maxModes = 2;
  settings.samples = 100;
  const std::vector<QualityRow> rows = modelQuality(input, settings);
  ASSERT_EQ(rows.size(), 1u) << "the radius is the only mode";
  // Compactness per landmark (errata E2): the variance of the radius, not n_p times it.
  EXPECT_NEAR(rows[0].compactness, variance, 0.01 * variance);
  EXPECT_GT(rows[0].compactnessFraction, 0.999);
  // One mode reconstructs every subject up to the faceting of its 16-gon landmarks, which lie
  // at most r (1 - cos(pi / 16)) inside the circle.
  EXPECT_LT(rows[0].reconstruction, 6.0 * (1.0 - std::cos(M_PI / 16.0)));
  // Instances drawn with the modes' variances (not their singular values, sqrt(n_s - 1) = 3.9
  // times wider) have radii among the subjects': the nearest lies a small part of an SD away.
  EXPECT_LT(rows[0].specificity, 0.25 * std::sqrt(variance)) << rows[0].specificity;
}

TEST(ModelQuality, GeneralizationLeavesTheSubjectOut)
{
  // Ten tubes each with a wave of its own frequency along it: no subject is a combination of
  // the others, so a model without the subject cannot reach it, while the full model can.
  QualityInput input;
  for (int s = 0; s < 10; ++s)
  {
    TriangleMesh landmarks = bentTube(6.0, 0.0, 16, 40), surface = bentTube(6.0, 0.0, 48, 120);
    for (TriangleMesh* m : {&landmarks, &surface})
    {
      for (int v = 0; v < m->vertexCount(); ++v)
      {
        const double z = m->V(v, 2);
        const double r = 1.0 + 0.15 * std::sin((s + 1) * M_PI * z / 60.0);
        m->V(v, 0) *= r;
        m->V(v, 1) *= r;
      }
    }
    input.landmarks.push_back(landmarks.V);
    input.faces = landmarks.F;
    input.surfaces.push_back(surface);
  }
  QualitySettings settings;
  settings.maxModes = 8;
  settings.samples = 10;
  const std::vector<QualityRow> rows = modelQuality(input, settings);
  ASSERT_EQ(rows.size(), 8u);
  std::cout << "8 modes: reconstruction " << rows[7].reconstruction << " mm, generalization "
            << rows[7].generalization << " mm\n";
  // Left in, the subject would be reconstructed: generalization would equal reconstruction.
  EXPECT_GT(rows[7].generalization, 3.0 * rows[7].reconstruction);
}
