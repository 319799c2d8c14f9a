#include "Registration/ColonRegistration.h"

#include "Core/Errors.h"
#include "Mesh/TriangleTree.h"
#include "Parameterization/TubeParameterization.h"
#include "Phantoms/RegistrationPhantoms.h"
#include "Shape/ParameterLocator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

using namespace tubular;
using namespace tubular::phantoms;

namespace
{

struct Parameterized
{
  ColonScan scan;
  TubeParameterization parameterization;
};

Parameterized parameterized(const ColonMaterial& material, const ColonScanPlacement& placement)
{
  Parameterized p;
  p.scan = placeColonScan(material, placement);
  p.parameterization = parameterizeTube(p.scan.mesh);
  return p;
}

double percentile(std::vector<double> x, double q)
{
  std::sort(x.begin(), x.end());
  return x[static_cast<size_t>(std::min<double>(x.size() - 1, std::floor(q * (x.size() - 1))))];
}

struct PointErrors
{
  std::vector<double> errors; // mm on the target
  int outside = 0;
};

// Material points spread over the part both scans hold, and the polyps: each found on the
// source surface, mapped, and compared with where the material point lies in the target.
PointErrors pointErrors(const ColonMaterial& material, const Parameterized& source,
                        const Parameterized& target, const ColonRegistration& registration)
{
  const MapPointLocator locate(source.parameterization.tube.mesh, source.parameterization.map);
  const shape::ParameterLocator back(target.parameterization.tube.mesh,
                                     target.parameterization.map);
  PointErrors result;
  std::vector<std::pair<double, double>> points;
  for (int k = 0; k < 240; ++k)
  {
    // A low-discrepancy spread: s by the golden ratio, the angle by the silver one.
    const double s = 0.03 + 0.94 * std::fmod(0.5 + k * 0.6180339887, 1.0);
    const double angle = kTwoPi * std::fmod(0.25 + k * 0.4142135624, 1.0);
    points.emplace_back(angle, s);
  }
  for (const SessilePolyp& polyp : material.polyps)
  {
    points.emplace_back(polyp.angle, polyp.position);
  }
  for (const auto& [angle, s] : points)
  {
    if (!source.scan.holds(s) || !target.scan.holds(s))
    {
      continue;
    }
    const Eigen::Vector3d p = source.scan.point(angle, s);
    const Eigen::Vector2d u = locate.locate(p);
    bool inside = false;
    const Eigen::Vector2d v = registration.map(u(0), u(1), &inside);
    if (!inside)
    {
      ++result.outside;
      continue;
    }
    const Eigen::Vector3d q = back.locate(v(0), v(1)).point;
    result.errors.push_back((q - target.scan.point(angle, s)).norm());
  }
  return result;
}

DetectionColonSpec materialSpec()
{
  DetectionColonSpec spec;
  spec.length = 520.0;
  spec.radius = 19.0;
  spec.polyps = 8;
  spec.seed = 5;
  return spec;
}

// Registers supine to prone and back; the bounds on the point errors on the target, and
// the round trip: a point mapped supine to prone and back to supine lands within 2 mm (median) of
// where it started.
void expectMatched(const ColonMaterial& material, const ColonScanPlacement& supine,
                   const ColonScanPlacement& prone)
{
  const Parameterized a = parameterized(material, supine);
  const Parameterized b = parameterized(material, prone);
  std::vector<ColonRegistration> registrations;
  for (const bool swapped : {false, true})
  {
    const Parameterized& source = swapped ? b : a;
    const Parameterized& target = swapped ? a : b;
    registrations.push_back(
        registerColons(source.parameterization.tube.mesh, source.parameterization.map,
                       target.parameterization.tube.mesh, target.parameterization.map));
    const ColonRegistration& registration = registrations.back();
    const PointErrors e = pointErrors(material, source, target, registration);
    ASSERT_GT(e.errors.size(), 200u);
    const double median = percentile(e.errors, 0.5), p90 = percentile(e.errors, 0.9);
    std::printf("%s: median %.2f mm, 90th %.2f mm, max %.2f mm, outside %d; correlation %.3f "
                "(coarse %.3f), residual %.2f mm, min Jacobian %.3f, reversed %d\n",
                swapped ? "prone to supine" : "supine to prone", median, p90,
                *std::max_element(e.errors.begin(), e.errors.end()), e.outside,
                registration.correlation(), registration.coarseCorrelation(),
                registration.meanResidual(), registration.minimumJacobian(),
                registration.reversed());
    EXPECT_LE(median, 6.0);
    EXPECT_LE(p90, 15.0);
    std::printf("  contrast against the other direction %.3f\n", registration.contrast());
    EXPECT_FALSE(registration.poorMatch());
    EXPECT_GT(registration.minimumJacobian(), 0.0);
  }
  // The round trip over the supine's map, in 3D mm on the supine.
  const shape::ParameterLocator supineSurface(a.parameterization.tube.mesh, a.parameterization.map);
  const double h = a.parameterization.map.length;
  std::vector<double> trip;
  for (int k = 0; k < 300; ++k)
  {
    const double angle = kTwoPi * std::fmod(0.1 + k * 0.4142135624, 1.0);
    const double axial = h * (0.05 + 0.9 * std::fmod(0.3 + k * 0.6180339887, 1.0));
    bool there = false, back = false;
    const Eigen::Vector2d v = registrations[0].map(angle, axial, &there);
    const Eigen::Vector2d w = registrations[1].map(v(0), v(1), &back);
    if (there && back)
    {
      trip.push_back(
          (supineSurface.locate(w(0), w(1)).point - supineSurface.locate(angle, axial).point)
              .norm());
    }
  }
  ASSERT_GT(trip.size(), 250u);
  std::printf("round trip supine - prone - supine: median %.2f mm, 90th %.2f mm\n",
              percentile(trip, 0.5), percentile(trip, 0.9));
  EXPECT_LE(percentile(trip, 0.5), 2.0);
}

} // namespace

TEST(ColonRegistrationPhantom, EachScanHoldsTheMaterialWallWhereItSaysItDoes)
{
  // The known correspondence: a material point lies on each scan's surface, the material's ends
  // at the scan's first and last rings (the other way round when reversed), its polyps where the
  // wall stands in by their heights.
  const ColonMaterial material = colonMaterial(materialSpec());
  ColonScanPlacement placement;
  placement.vertexCount = 20000;
  placement.stretch = 0.15;
  placement.twist = 0.6;
  placement.distension = 0.15;
  placement.roll = 2.0;
  placement.turnedOver = true;
  placement.wobble = 12.0;
  placement.from = 0.05;
  placement.to = 0.9;
  for (const bool reversed : {false, true})
  {
    placement.reversed = reversed;
    const ColonScan scan = placeColonScan(material, placement);
    const TriangleTree tree(scan.mesh.V, scan.mesh.F);
    double worst = 0.0;
    for (int k = 0; k < 200; ++k)
    {
      const double s = 0.05 + 0.85 * std::fmod(0.5 + k * 0.6180339887, 1.0);
      const double angle = kTwoPi * std::fmod(0.25 + k * 0.4142135624, 1.0);
      worst = std::max(worst, tree.closestPoint(scan.point(angle, s)).distance);
    }
    // mm: the point lies on the smooth wall, the mesh is flat between vertices 2.7 mm apart; a
    // point misplaced on the wall would be off by up to a fold's height (4.5 mm).
    EXPECT_LT(worst, 1.0);
    // The ends: the first ring's centre near the material's first end (or last, reversed).
    const int around = static_cast<int>(
        std::lround(std::sqrt(placement.vertexCount * kTwoPi * material.spec.radius /
                              (material.spec.length * (placement.to - placement.from)))));
    Eigen::Vector3d first = Eigen::Vector3d::Zero(), start = Eigen::Vector3d::Zero(),
                    end = Eigen::Vector3d::Zero();
    for (int i = 0; i < around; ++i)
    {
      first += scan.mesh.V.row(i).transpose() / around;
    }
    for (int i = 0; i < 24; ++i)
    {
      start += scan.point(kTwoPi * i / 24, placement.from) / 24.0;
      end += scan.point(kTwoPi * i / 24, placement.to) / 24.0;
    }
    EXPECT_LT(((reversed ? end : start) - first).norm(), 3.0);
    EXPECT_GT(((reversed ? start : end) - first).norm(), 50.0);
    EXPECT_TRUE(scan.holds(0.5));
    EXPECT_FALSE(scan.holds(0.95));
    // Each polyp's top stands in from the wall around it: half its size away along or around,
    // the wall lies further from the ring's centre by at least a third of the polyp's height.
    int polyps = 0;
    for (size_t k = 0; k < material.polyps.size(); ++k)
    {
      const SessilePolyp& polyp = material.polyps[k];
      if (!scan.holds(polyp.position - 0.02) || !scan.holds(polyp.position + 0.02))
      {
        continue;
      }
      ++polyps;
      const auto radius = [&](double angle, double s)
      {
        Eigen::Vector3d centre = Eigen::Vector3d::Zero();
        for (int i = 0; i < 48; ++i)
        {
          centre += scan.point(kTwoPi * i / 48, s) / 48.0;
        }
        return (scan.point(angle, s) - centre).norm();
      };
      const double top = radius(polyp.angle, polyp.position);
      EXPECT_LT((scan.polypTops[k] - scan.point(polyp.angle, polyp.position)).norm(), 1e-9);
      const double da = 0.5 * polyp.size / material.spec.radius;
      const double ds = 0.5 * polyp.size / material.spec.length;
      for (const auto& [angle, s] : {std::pair<double, double>{polyp.angle + da, polyp.position},
                                     {polyp.angle - da, polyp.position},
                                     {polyp.angle, polyp.position + ds},
                                     {polyp.angle, polyp.position - ds}})
      {
        EXPECT_GT(radius(angle, s) - top, polyp.height / 3.0) << "polyp " << k;
      }
    }
    EXPECT_GE(polyps, 6);
  }
}

// Supine and prone: centrelines of their own, meshes of their own (42,000 vertices on staggered
// rings against 30,000 on aligned ones), the body turned over, the prone 8 % longer with its
// ends cut elsewhere.
static std::pair<ColonScanPlacement, ColonScanPlacement> supineAndProne()
{
  return supineAndPronePlacements(42000, 30000, false);
}

TEST(ColonRegistration, ScansOfOneColonOnOtherCentrelinesMeshesAndBodyTurnsAreMatched)
{
  const auto [supine, prone] = supineAndProne();
  expectMatched(colonMaterial(materialSpec()), supine, prone);
}

// The whole case: the prone also stretched along by +-15 %, twisted by +-35 degrees, distended by
// +-15 %, rolled by 120 degrees and scanned from its other end: the three teniae make turns a
// third apart look alike, the folds of each third tell them apart.
TEST(ColonRegistration, ProneAndSupineWithStretchTwistDistensionAndRollAreMatched)
{
  const auto [supine, prone] = supineAndPronePlacements(42000, 30000, true);
  expectMatched(colonMaterial(materialSpec()), supine, prone);
}

// Two colons that share no structure (other folds, other polyps): the registration says it is a
// poor match rather than giving a confident answer.
TEST(ColonRegistration, UnrelatedColonsAreReportedAsAPoorMatch)
{
  const auto [supine, prone] = supineAndProne();
  DetectionColonSpec other = materialSpec();
  other.seed = 23;
  const Parameterized a = parameterized(colonMaterial(materialSpec()), supine);
  const Parameterized b = parameterized(colonMaterial(other), prone);
  const ColonRegistration registration =
      registerColons(a.parameterization.tube.mesh, a.parameterization.map,
                     b.parameterization.tube.mesh, b.parameterization.map);
  std::printf("unrelated: correlation %.3f (coarse %.3f), contrast %.3f, residual %.2f mm\n",
              registration.correlation(), registration.coarseCorrelation(), registration.contrast(),
              registration.meanResidual());
  EXPECT_TRUE(registration.poorMatch());
  EXPECT_GT(registration.minimumJacobian(), 0.0);
}

// The prone collapsed over two stretches of 40 mm: three segments, each parameterized on its own
// (its own seam, its own first end). Supine to prone, the points the prone holds are matched
// within the bounds and those in a collapsed stretch are said to be in a gap and placed at its
// nearer end (those more than 6 mm inside a stretch); prone to supine, every point of the three
// segments is matched.
TEST(ColonRegistration, AColonCollapsedInPlacesIsMatchedAcrossItsGaps)
{
  auto [supine, prone] = supineAndProne();
  prone.stretch = 0.15;
  prone.twist = 0.61;
  prone.roll = 2.1;
  prone.reversed = true;
  const double L = materialSpec().length;
  prone.collapsed = {{0.30, 0.30 + 40.0 / L}, {0.62, 0.62 + 40.0 / L}};
  const ColonMaterial material = colonMaterial(materialSpec());
  const Parameterized a = parameterized(material, supine);
  const ColonScan b = placeColonScan(material, prone);
  ASSERT_EQ(b.segments.size(), 3u);
  std::vector<TubeParameterization> pieces;
  for (const TriangleMesh& segment : b.segments)
  {
    pieces.push_back(parameterizeTube(segment));
  }
  std::vector<ColonSurfacePiece> pronePieces,
      supinePieces{{&a.parameterization.tube.mesh, &a.parameterization.map}};
  for (const TubeParameterization& p : pieces)
  {
    pronePieces.push_back({&p.tube.mesh, &p.map});
  }
  const auto inCollapsed = [&](double s)
  {
    for (const auto& [from, to] : prone.collapsed)
    {
      if (s >= from && s <= to)
      {
        return true;
      }
    }
    return false;
  };
  // Supine to prone.
  {
    const ColonRegistration registration = registerColons(supinePieces, pronePieces);
    const MapPointLocator locate(a.parameterization.tube.mesh, a.parameterization.map);
    std::vector<std::unique_ptr<shape::ParameterLocator>> onProne;
    for (const TubeParameterization& p : pieces)
    {
      onProne.push_back(std::make_unique<shape::ParameterLocator>(p.tube.mesh, p.map));
    }
    std::vector<double> errors, gapErrors;
    int gapPoints = 0, saidInGap = 0;
    for (int k = 0; k < 400; ++k)
    {
      const double s = 0.04 + 0.92 * std::fmod(0.5 + k * 0.6180339887, 1.0);
      const double angle = kTwoPi * std::fmod(0.25 + k * 0.4142135624, 1.0);
      if (!b.holds(s) && !inCollapsed(s))
      {
        continue; // beyond the prone's ends
      }
      const Eigen::Vector2d u = locate.locate(a.scan.point(angle, s));
      const ColonMappedPoint m = registration.mapPoint(0, u(0), u(1));
      const Eigen::Vector3d q =
          onProne[static_cast<size_t>(m.piece)]->locate(m.coordinates(0), m.coordinates(1)).point;
      if (inCollapsed(s))
      {
        // Within a few millimetres of a gap's end the alignment may land on the wall there.
        const double margin = 6.0 / L;
        if (inCollapsed(s - margin) && inCollapsed(s + margin))
        {
          ++gapPoints;
          saidInGap += m.inGap ? 1 : 0;
        }
        // Where the wall is seen again: the nearer end of the collapsed stretch.
        double nearest = 1e300;
        for (const auto& [from, to] : prone.collapsed)
        {
          for (const double end : {from - 0.002, to + 0.002})
          {
            nearest = std::min(nearest, (q - b.point(angle, end)).norm());
          }
        }
        gapErrors.push_back(nearest);
        continue;
      }
      errors.push_back((q - b.point(angle, s)).norm());
    }
    ASSERT_GT(errors.size(), 250u);
    ASSERT_GT(gapPoints, 25);
    const double median = percentile(errors, 0.5), p90 = percentile(errors, 0.9);
    std::printf("supine to collapsed prone: median %.2f mm, 90th %.2f mm; in the gaps %d of %d "
                "said so, %.1f mm (median) from the gap's nearer end\n",
                median, p90, saidInGap, gapPoints, percentile(gapErrors, 0.5));
    EXPECT_LE(median, 6.0);
    EXPECT_LE(p90, 15.0);
    EXPECT_GE(saidInGap, gapPoints * 9 / 10);
    EXPECT_LE(percentile(gapErrors, 0.5), 15.0);
    EXPECT_FALSE(registration.poorMatch());
  }
  // Prone (three segments) to supine.
  {
    const ColonRegistration registration = registerColons(pronePieces, supinePieces);
    const shape::ParameterLocator onSupine(a.parameterization.tube.mesh, a.parameterization.map);
    std::vector<double> errors;
    int inGap = 0;
    for (size_t piece = 0; piece < pieces.size(); ++piece)
    {
      const MapPointLocator locate(pieces[piece].tube.mesh, pieces[piece].map);
      for (int k = 0; k < 400; ++k)
      {
        const double s = 0.04 + 0.92 * std::fmod(0.5 + k * 0.6180339887, 1.0);
        const double angle = kTwoPi * std::fmod(0.25 + k * 0.4142135624, 1.0);
        if (!b.holds(s) || !a.scan.holds(s))
        {
          continue;
        }
        double distance = 0.0;
        const Eigen::Vector2d u = locate.locate(b.point(angle, s), &distance);
        if (distance > 0.5)
        {
          continue; // on another segment
        }
        const ColonMappedPoint m = registration.mapPoint(static_cast<int>(piece), u(0), u(1));
        inGap += m.inGap ? 1 : 0;
        const Eigen::Vector3d q = onSupine.locate(m.coordinates(0), m.coordinates(1)).point;
        errors.push_back((q - a.scan.point(angle, s)).norm());
      }
    }
    ASSERT_GT(errors.size(), 250u);
    std::printf("collapsed prone to supine: median %.2f mm, 90th %.2f mm over %zu points\n",
                percentile(errors, 0.5), percentile(errors, 0.9), errors.size());
    EXPECT_LE(percentile(errors, 0.5), 6.0);
    EXPECT_LE(percentile(errors, 0.9), 15.0);
    EXPECT_EQ(inGap, 0);
  }
}
