#include "Detection/PolypDetection.h"
#include "Core/Errors.h"
#include "Mesh/MeshGeometry.h"
#include "Phantoms/PolypPhantoms.h"
#include "Phantoms/TubePhantoms.h"
#include "PolypMatching.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace tubular;

namespace
{

// A sphere of radius r meshed finely: every vertex a cap of curvature 1/r.
TriangleMesh sphere(double r, int rings)
{
  TriangleMesh mesh;
  const int around = 2 * rings;
  mesh.V.resize((rings - 1) * around + 2, 3);
  mesh.V.row(0) << 0, 0, r;
  int v = 1;
  for (int i = 1; i < rings; ++i)
  {
    const double polar = M_PI * i / rings;
    for (int j = 0; j < around; ++j)
    {
      const double azimuth = 2.0 * M_PI * (j + 0.5 * (i % 2)) / around;
      mesh.V.row(v++) << r * std::sin(polar) * std::cos(azimuth),
          r * std::sin(polar) * std::sin(azimuth), r * std::cos(polar);
    }
  }
  mesh.V.row(v) << 0, 0, -r;
  std::vector<Eigen::Vector3i> faces;
  for (int j = 0; j < around; ++j)
  {
    faces.emplace_back(0, 1 + j, 1 + (j + 1) % around);
    const int last = 1 + (rings - 2) * around;
    faces.emplace_back(v, last + (j + 1) % around, last + j);
  }
  for (int i = 1; i + 1 < rings; ++i)
  {
    const int a = 1 + (i - 1) * around, b = 1 + i * around;
    for (int j = 0; j < around; ++j)
    {
      const int j1 = (j + 1) % around;
      faces.emplace_back(a + j, b + j, a + j1);
      faces.emplace_back(a + j1, b + j, b + j1);
    }
  }
  mesh.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f)
  {
    mesh.F.row(static_cast<Eigen::Index>(f)) = faces[f].transpose();
  }
  return mesh;
}

} // namespace

TEST(SurfaceCurvature, ACylinderIsARutAndASphereACapByHand)
{
  // A cylinder of radius 20 seen from inside (normals towards the axis): k1 = 0 along it,
  // k2 = -1/20 around it: shape index -0.5, curvedness 1/(20 sqrt 2).
  const TriangleMesh tube = phantoms::openCylinder(20.0, 80.0, 160, 120);
  Eigen::MatrixX3d towardsAxis(tube.vertexCount(), 3);
  for (int v = 0; v < tube.vertexCount(); ++v)
  {
    towardsAxis.row(v) = -Eigen::Vector3d(tube.V(v, 0), tube.V(v, 1), 0.0).normalized();
  }
  const SurfaceCurvature c = surfaceCurvature(tube, towardsAxis, 2.5);
  int checked = 0;
  for (int v = 0; v < tube.vertexCount(); v += 97)
  {
    if (tube.V(v, 2) < 10.0 || tube.V(v, 2) > 70.0)
    {
      continue; // away from the rims
    }
    EXPECT_NEAR(c.k1[v], 0.0, 2e-3) << v;
    EXPECT_NEAR(c.k2[v], -1.0 / 20.0, 2e-3) << v;
    EXPECT_NEAR(c.shapeIndex[v], -0.5, 0.03) << v;
    EXPECT_NEAR(c.curvedness[v], 1.0 / (20.0 * std::sqrt(2.0)), 2e-3) << v;
    ++checked;
  }
  EXPECT_GT(checked, 50);
  // A ball of radius 4 seen from outside (normals out of it): a cap, curvature 1/4 both ways.
  const TriangleMesh ball = sphere(4.0, 60);
  Eigen::MatrixX3d out(ball.vertexCount(), 3);
  for (int v = 0; v < ball.vertexCount(); ++v)
  {
    out.row(v) = ball.V.row(v).normalized();
  }
  const SurfaceCurvature b = surfaceCurvature(ball, out, 1.5);
  for (int v = 0; v < ball.vertexCount(); v += 37)
  {
    EXPECT_NEAR(b.k1[v], 0.25, 0.01) << v;
    EXPECT_NEAR(b.k2[v], 0.25, 0.01) << v;
    EXPECT_NEAR(b.shapeIndex[v], 1.0, 0.02) << v;
  }
}

namespace
{

// Prints each polyp and what found it, and every false candidate.
tubular::testing::PolypMatch score(const phantoms::DetectionColonPhantom& phantom,
                                   const PolypDetection& detection)
{
  const tubular::testing::PolypMatch m = tubular::testing::matchPolyps(phantom, detection);
  for (size_t p = 0; p < phantom.polyps.size(); ++p)
  {
    const phantoms::SessilePolyp& polyp = phantom.polyps[p];
    const int best = m.candidateOf[p];
    std::printf("  polyp at (%.1f %.1f %.1f) %.1f mm (height %.1f)%s: %s", polyp.top.x(),
                polyp.top.y(), polyp.top.z(), polyp.size, polyp.height,
                polyp.nextToFold ? " next to a fold" : "", best >= 0 ? "found" : "MISSED");
    if (best >= 0)
    {
      std::printf(", measured %.1f mm, height %.1f, at %.1f mm", detection.candidates[best].size,
                  detection.candidates[best].height,
                  (detection.candidates[best].top - polyp.top).norm());
    }
    std::printf("\n");
  }
  for (size_t c = 0; c < detection.candidates.size(); ++c)
  {
    if (!m.used[c])
    {
      const PolypCandidate& k = detection.candidates[c];
      std::printf("  false candidate at (%.1f, %.1f, %.1f): %.1f mm, height %.1f, elongation "
                  "%.2f, score %.2f\n",
                  k.top.x(), k.top.y(), k.top.z(), k.size, k.height, k.elongation, k.score);
    }
  }
  return m;
}

} // namespace

TEST(PolypDetection, FindsThePolypsOfSixMillimetresAndMoreWithFewFalseCandidates)
{
  phantoms::DetectionColonSpec spec;
  spec.vertexCount = 120000;
  spec.polyps = 10;
  spec.seed = 3;
  const phantoms::DetectionColonPhantom phantom = phantoms::detectionColonPhantom(spec);
  const PolypDetection detection = detectPolyps(phantom.mesh);
  std::printf("%d regions; dropped: %d near an opening, %d elongated, %d flat, %d small, %d not "
              "isolated\n",
              detection.regions, detection.nearAnOpening, detection.elongated, detection.tooFlat,
              detection.tooSmall, detection.notIsolated);
  const tubular::testing::PolypMatch s = score(phantom, detection);
  ASSERT_GE(s.reportable, 6);
  // Every reportable polyp, no more than 3 false candidates, sizes within 1.5 mm.
  EXPECT_EQ(s.found, s.reportable);
  EXPECT_LE(s.falseCandidates, 3);
  EXPECT_LE(s.worstSizeError, 1.5);
  // Ranked by score; none measured more than 1 mm under the minimum size (its uncertainty).
  for (size_t c = 0; c < detection.candidates.size(); ++c)
  {
    EXPECT_GE(detection.candidates[c].size, 5.0);
    if (c > 0)
    {
      EXPECT_LE(detection.candidates[c].score, detection.candidates[c - 1].score);
    }
  }
}

TEST(PolypDetection, FoldsAndTeniaeAloneGiveNoCandidate)
{
  for (std::uint64_t seed : {3u, 11u})
  {
    phantoms::DetectionColonSpec spec;
    spec.vertexCount = 120000;
    spec.polyps = 0;
    spec.seed = seed;
    const phantoms::DetectionColonPhantom phantom = phantoms::detectionColonPhantom(spec);
    ASSERT_GT(phantom.folds.size(), 40u);
    const PolypDetection detection = detectPolyps(phantom.mesh);
    std::printf("seed %d: %d cap-like regions, %d not isolated, %d elongated, %d flat, %d small\n",
                static_cast<int>(seed), detection.regions, detection.notIsolated,
                detection.elongated, detection.tooFlat, detection.tooSmall);
    EXPECT_GT(detection.regions, 0); // fold ends and junctions look cap-like: the tests matter
    EXPECT_EQ(detection.candidates.size(), 0u) << "seed " << seed;
  }
}

TEST(PolypDetection, TheSameColonAtTwoResolutionsGivesTheSameCandidates)
{
  phantoms::DetectionColonSpec spec;
  spec.polyps = 10;
  spec.seed = 3;
  spec.vertexCount = 90000;
  const phantoms::DetectionColonPhantom coarse = phantoms::detectionColonPhantom(spec);
  spec.vertexCount = 210000;
  const phantoms::DetectionColonPhantom fine = phantoms::detectionColonPhantom(spec);
  // Every size: a polyp measured 6.0 mm at one resolution and 5.9 at the other would come and go
  // at the reporting threshold, which is the threshold's doing, not the detector's.
  PolypDetectionOptions options;
  options.minimumSize = 0.0;
  const PolypDetection a = detectPolyps(coarse.mesh, options), b = detectPolyps(fine.mesh, options);
  ASSERT_FALSE(a.candidates.empty());
  EXPECT_EQ(a.candidates.size(), b.candidates.size());
  for (const PolypCandidate& c : a.candidates)
  {
    double nearest = 1e9;
    for (const PolypCandidate& d : b.candidates)
    {
      nearest = std::min(nearest, (c.top - d.top).norm());
    }
    EXPECT_LT(nearest, 2.0) << "candidate of " << c.size << " mm";
  }
}

TEST(PolypDetection, RefusesWhatIsNotASurfaceToRead)
{
  EXPECT_THROW(detectPolyps(TriangleMesh{}), InvalidInputError);
  PolypDetectionOptions options;
  options.sensitivity = 4;
  EXPECT_THROW(detectPolyps(phantoms::openCylinder(10.0, 40.0, 24, 20), options),
               InvalidInputError);
}
