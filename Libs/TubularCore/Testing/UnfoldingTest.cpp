#include "Core/Errors.h"
#include "Mesh/MeshGeometry.h"
#include "Mesh/TriangleTree.h"
#include "Parameterization/TubeParameterization.h"
#include "Phantoms/TubePhantoms.h"
#include "Unfolding/Centreline.h"
#include "Unfolding/FlatMesh.h"
#include "Unfolding/FlatNavigation.h"
#include "Unfolding/ShadingNormals.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <map>

using namespace tubular;

namespace
{

struct Unfolded
{
  TubeParameterization map;
  FlatMesh flat;
};

const phantoms::ColonPhantom& colon()
{
  static const phantoms::ColonPhantom phantom = []
  {
    phantoms::ColonSpec spec;
    spec.vertexCount = 40000;
    return phantoms::colonPhantom(spec);
  }();
  return phantom;
}

Unfolded unfold(const TriangleMesh& mesh, ParameterizationMethod method)
{
  TubeParameterizationOptions options;
  options.method = method;
  Unfolded result{parameterizeTube(mesh, options), {}};
  result.flat = unfoldToRectangle(result.map.tube.mesh, result.map.map);
  return result;
}

double signedArea2D(const FlatMesh& flat, int f)
{
  const auto& V = flat.plane.V;
  const auto& F = flat.plane.F;
  const double ax = V(F(f, 1), 0) - V(F(f, 0), 0), ay = V(F(f, 1), 1) - V(F(f, 0), 1);
  const double bx = V(F(f, 2), 0) - V(F(f, 0), 0), by = V(F(f, 2), 1) - V(F(f, 0), 1);
  return 0.5 * (ax * by - ay * bx);
}

double surfaceArea3D(const FlatMesh& flat, int f)
{
  const Eigen::Vector3d a = flat.surface.row(flat.plane.F(f, 0)),
                        b = flat.surface.row(flat.plane.F(f, 1)),
                        c = flat.surface.row(flat.plane.F(f, 2));
  return 0.5 * (b - a).cross(c - a).norm();
}

// Share of each polyp's flat area relative to its share of the surface: 1 means kept.
std::map<int, double> polypShares(const Unfolded& u, const std::vector<int>& labels)
{
  std::map<int, double> flatArea, realArea;
  double flatTotal = 0.0, realTotal = 0.0;
  for (int f = 0; f < u.flat.plane.faceCount(); ++f)
  {
    const int label = labels[u.flat.sourceFace[f]];
    const double a = signedArea2D(u.flat, f), r = surfaceArea3D(u.flat, f);
    flatArea[label] += a;
    realArea[label] += r;
    flatTotal += a;
    realTotal += r;
  }
  std::map<int, double> shares;
  for (const auto& [label, area] : flatArea)
  {
    if (label > 0)
    {
      shares[label] = (area / flatTotal) / (realArea[label] / realTotal);
    }
  }
  return shares;
}

} // namespace

TEST(Unfolding, CoversTheRectangleOnceAndKeepsEveryBitOfSurface)
{
  for (auto method : {ParameterizationMethod::Stretch, ParameterizationMethod::Conformal})
  {
    const Unfolded u = unfold(colon().mesh, method);
    double flatTotal = 0.0, absoluteTotal = 0.0, realTotal = 0.0;
    int flipped = 0;
    for (int f = 0; f < u.flat.plane.faceCount(); ++f)
    {
      const double a = signedArea2D(u.flat, f);
      flipped += a <= 0.0;
      flatTotal += a;
      absoluteTotal += std::abs(a);
      realTotal += surfaceArea3D(u.flat, f);
    }
    const double rectangle = kTwoPi * u.map.map.length;
    EXPECT_EQ(flipped, 0);
    EXPECT_NEAR(flatTotal / rectangle, 1.0, 1e-6);
    // All positive and summing to the rectangle: nothing overlaps.
    EXPECT_NEAR(absoluteTotal / rectangle, 1.0, 1e-6);
    EXPECT_NEAR(realTotal / surfaceArea(u.map.tube.mesh), 1.0, 1e-9);
    EXPECT_GE(u.flat.plane.V.col(0).minCoeff(), 0.0);
    EXPECT_LE(u.flat.plane.V.col(0).maxCoeff(), kTwoPi);
  }
}

TEST(Unfolding, StretchKeepsThePolypsTheConformalMapShrinks)
{
  const phantoms::ColonPhantom& phantom = colon();
  const Unfolded stretch = unfold(phantom.mesh, ParameterizationMethod::Stretch);
  const Unfolded conformal = unfold(phantom.mesh, ParameterizationMethod::Conformal);
  ASSERT_EQ(stretch.map.tube.mesh.faceCount(), phantom.mesh.faceCount()); // labels still apply
  const auto kept = polypShares(stretch, phantom.polypLabel);
  const auto shrunk = polypShares(conformal, phantom.polypLabel);
  double smallestFinger = 1e9;
  for (size_t k = 0; k < phantom.polyps.size(); ++k)
  {
    const int label = static_cast<int>(k) + 1;
    if (phantom.polyps[k].kind == phantoms::Polyp::Kind::Sessile)
    {
      EXPECT_GE(kept.at(label), 0.7) << "sessile polyp " << label;
    }
    else
    {
      // The symmetric stretch trades some area of a long finger for angles: it keeps at least
      // half of its share and clearly more than the conformal map does.
      EXPECT_GE(kept.at(label), 0.5) << "finger " << label;
      EXPECT_GE(kept.at(label), 1.5 * shrunk.at(label)) << "finger " << label;
      smallestFinger = std::min(smallestFinger, shrunk.at(label));
    }
  }
  EXPECT_LT(smallestFinger, 0.3);
}

TEST(Centreline, OfACylinderIsItsAxis)
{
  const TubeParameterization result = parameterizeTube(phantoms::openCylinder(2.0, 10.0, 48, 40));
  const Centreline line = computeCentreline(result.tube.mesh, result.map, 21);
  ASSERT_EQ(line.points.rows(), 21);
  for (int j = 0; j < 21; ++j)
  {
    EXPECT_LT(line.points.row(j).head<2>().norm(), 1e-3);
    EXPECT_NEAR(line.points(j, 2), 10.0 * line.axial[j] / result.map.length, 0.05);
  }
}

TEST(Centreline, FollowsACurvedVessel)
{
  const double length = 40.0;
  const TriangleMesh vessel = phantoms::curvedVessel(3.0, length, 48, 160);
  const TubeParameterization result = parameterizeTube(vessel);
  const Centreline line = computeCentreline(result.tube.mesh, result.map);
  ASSERT_GE(line.points.rows(), 10);
  // The axis the phantom sweeps its (elliptic, centred) sections along: an arc of 120 degrees
  // in the x-z plane climbing in y.
  const double bend = 2.0 * M_PI / 3.0, arcRadius = length / bend;
  const auto axis = [&](double s)
  {
    return Eigen::Vector3d(arcRadius * (1.0 - std::cos(bend * s)), 0.15 * length * s * s,
                           arcRadius * std::sin(bend * s));
  };
  std::vector<Eigen::Vector3d> axisPoints;
  double axisLength = 0.0;
  for (int k = 0; k <= 4000; ++k)
  {
    axisPoints.push_back(axis(k / 4000.0));
    if (k > 0)
    {
      axisLength += (axisPoints[k] - axisPoints[k - 1]).norm();
    }
  }
  double worst = 0.0, lineLength = 0.0;
  for (Eigen::Index j = 0; j < line.points.rows(); ++j)
  {
    const Eigen::Vector3d p = line.points.row(j).transpose();
    double nearest = 1e300;
    for (const Eigen::Vector3d& q : axisPoints)
    {
      nearest = std::min(nearest, (p - q).norm());
    }
    worst = std::max(worst, nearest);
    if (j > 0)
    {
      lineLength += (line.points.row(j) - line.points.row(j - 1)).norm();
    }
  }
  EXPECT_LT(worst, 0.5) << "a centreline point is that far (mm) from the axis";
  // It runs the whole length, from one end's centre to the other's.
  EXPECT_NEAR(lineLength, axisLength, 0.05 * axisLength);
  const auto loopCentroid = [&](const std::vector<int>& loop)
  {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int v : loop)
    {
      sum += result.tube.mesh.V.row(v).transpose();
    }
    return Eigen::Vector3d(sum / static_cast<double>(loop.size()));
  };
  EXPECT_LT((line.points.row(0).transpose() - loopCentroid(result.tube.ends.first)).norm(), 0.3);
  EXPECT_LT(
      (line.points.row(line.points.rows() - 1).transpose() - loopCentroid(result.tube.ends.second))
          .norm(),
      0.3);
}

TEST(ShadingNormals, FaceTheViewerWhereTheWallFacesTheCentreline)
{
  const Unfolded u =
      unfold(phantoms::openCylinder(2.0, 10.0, 48, 40), ParameterizationMethod::Stretch);
  const Centreline line = computeCentreline(u.map.tube.mesh, u.map.map);
  const Eigen::MatrixX3d normals = centrelineViewNormals(
      u.flat, flatSurfaceNormals(u.flat, vertexNormals(u.map.tube.mesh)), line);
  for (int v = 0; v < u.flat.plane.vertexCount(); ++v)
  {
    EXPECT_GT(normals(v, 2), 0.99); // a cylinder's wall faces its axis everywhere
    EXPECT_NEAR(normals.row(v).norm(), 1.0, 1e-12);
  }
}

TEST(FlatNavigation, PixelToSurfaceToPixelRoundTripsAndTheCameraSeesThePoint)
{
  const Unfolded u = unfold(colon().mesh, ParameterizationMethod::Stretch);
  const Centreline line = computeCentreline(u.map.tube.mesh, u.map.map);
  const Eigen::MatrixX3d normals = flatSurfaceNormals(u.flat, vertexNormals(u.map.tube.mesh));
  const FlatNavigator navigator(u.flat, line, normals);
  const FlatImageLayout layout = layoutFlatImage(u.map.map.length, 300, 0);
  int fallbacks = 0, checked = 0;
  for (int y = 3; y < layout.height; y += 37)
  {
    for (int x = 2; x < layout.width; x += 23)
    {
      const auto hit = navigator.hitAtParameter(layout.parameterOfPixel(x, y));
      if (!hit)
      {
        continue;
      }
      const Eigen::Vector2d back = navigator.parameterOfPoint(hit->point);
      const Eigen::Vector2i pixel = layout.pixelOfParameter(back.x(), back.y());
      EXPECT_LE(std::abs(pixel.x() - x), 1);
      EXPECT_LE(std::abs(pixel.y() - y), 1);
      const CameraPose pose = navigator.cameraFor(*hit);
      fallbacks += pose.fallback;
      // An independent, brute-force ray cast: nothing between the camera and the point.
      const Eigen::Vector3d towards = hit->point - pose.position;
      const Eigen::Vector3d end = hit->point - towards * 1e-4;
      bool blocked = false;
      const TriangleMesh& surface = u.map.tube.mesh;
      for (int f = 0; f < surface.faceCount() && !blocked; ++f)
      {
        blocked =
            segmentCrossesTriangle(pose.position, end, surface.V.row(surface.F(f, 0)),
                                   surface.V.row(surface.F(f, 1)), surface.V.row(surface.F(f, 2)));
      }
      EXPECT_FALSE(blocked) << "pixel " << x << "," << y;
      ++checked;
    }
  }
  EXPECT_GT(checked, 50);
  RecordProperty("fallbacks", fallbacks);
}

TEST(FlatNavigation, LayoutFitsTheRectangleAndCountsPixelsFromTheTopLeft)
{
  const FlatImageLayout layout = layoutFlatImage(4.0 * kTwoPi, 100, 0);
  EXPECT_EQ(layout.height, 400);
  // Top-left pixel: angle near 0, axial near h (the second end is at the top).
  const Eigen::Vector2d topLeft = layout.parameterOfPixel(0, 0);
  EXPECT_NEAR(topLeft.x(), 0.5 * kTwoPi / 100, 1e-12);
  EXPECT_NEAR(topLeft.y(), 4.0 * kTwoPi - 0.5 * kTwoPi / 100, 1e-12);
  const Eigen::Vector2i pixel = layout.pixelOfParameter(topLeft.x(), topLeft.y());
  EXPECT_EQ(pixel.x(), 0);
  EXPECT_EQ(pixel.y(), 0);
  EXPECT_THROW(layoutFlatImage(1.0, 0, 0), InvalidInputError);
}

TEST(FlatStrips, ClippingKeepsEveryBitOfAreaBetweenTheLevelsAndNothingElse)
{
  // A cylinder of radius 2 and length 13 mm (h = 6.5) with rings at irregular heights, clipped
  // between levels that cross faces (not at rings): the part's plane area is 2*pi*(to - from)
  // exactly, its surface area r * (its plane area), and its points lie on the input surface.
  const double radius = 2.0, length = 13.0;
  const Unfolded u =
      unfold(phantoms::openCylinder(radius, length, 37, 29), ParameterizationMethod::Stretch);
  const double h = u.flat.length;
  ASSERT_NEAR(h, length / radius, 0.02 * h);
  const double from = 0.313 * h, to = 0.777 * h;
  const FlatClip clip = clipFlatMesh(u.flat, from, to);
  double plane = 0.0, surface = 0.0;
  for (int f = 0; f < clip.flat.plane.faceCount(); ++f)
  {
    EXPECT_GT(signedArea2D(clip.flat, f), 0.0) << f; // still counter-clockwise, none degenerate
    plane += signedArea2D(clip.flat, f);
    surface += surfaceArea3D(clip.flat, f);
  }
  EXPECT_NEAR(plane, kTwoPi * (to - from), 1e-9 * plane);
  double all = 0.0, allSurface = 0.0;
  for (int f = 0; f < u.flat.plane.faceCount(); ++f)
  {
    all += signedArea2D(u.flat, f);
    allSurface += surfaceArea3D(u.flat, f);
  }
  // The stretch map of a cylinder is uniform: the part's share of the surface is its share of h.
  EXPECT_NEAR(surface / allSurface, (to - from) / h, 0.01);
  EXPECT_NEAR(clip.flat.plane.V.col(1).minCoeff(), from, 1e-12);
  EXPECT_NEAR(clip.flat.plane.V.col(1).maxCoeff(), to, 1e-12);
  const TriangleTree tree(u.map.tube.mesh.V, u.map.tube.mesh.F);
  for (int v = 0; v < clip.flat.plane.vertexCount(); v += 3)
  {
    EXPECT_LT(tree.closestPoint(clip.flat.surface.row(v).transpose()).distance, 1e-9) << v;
  }
  // Carried per-vertex data: the plane positions themselves come back.
  Eigen::MatrixX3d positions = u.flat.plane.V;
  const Eigen::MatrixX3d carried = clip.carry(positions, false);
  EXPECT_LT((carried - clip.flat.plane.V).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_THROW(clipFlatMesh(u.flat, to, from), InvalidInputError);
}

TEST(FlatStrips, NavigationFindsEachStripsOwnCentrelineAndNothingBetweenStrips)
{
  // Two cylinders of radii 2 and 5 mm laid side by side (scales 1 and 2.5), the second turned
  // half a turn: each strip's point lies on its own cylinder and its centreline point on that
  // cylinder's axis.
  const Unfolded thin =
      unfold(phantoms::openCylinder(2.0, 20.0, 32, 40), ParameterizationMethod::Stretch);
  Unfolded wide =
      unfold(phantoms::openCylinder(5.0, 30.0, 48, 30), ParameterizationMethod::Stretch);
  wide.flat.surface.col(0).array() += 100.0; // 100 mm to the right
  const Eigen::MatrixX3d thinNormals =
      flatSurfaceNormals(thin.flat, vertexNormals(thin.map.tube.mesh));
  Eigen::MatrixX3d wideNormals = flatSurfaceNormals(wide.flat, vertexNormals(wide.map.tube.mesh));
  Centreline wideLine = computeCentreline(wide.map.tube.mesh, wide.map.map);
  for (Eigen::Index i = 0; i < wideLine.points.rows(); ++i)
  {
    wideLine.points(i, 0) += 100.0;
  }
  turnFlatMesh(wide.flat);
  Centreline turned;
  turned.points = wideLine.points.colwise().reverse();
  for (auto it = wideLine.axial.rbegin(); it != wideLine.axial.rend(); ++it)
  {
    turned.axial.push_back(wide.flat.length - *it);
  }
  const FlatMesh joined = layOutStrips({&thin.flat, &wide.flat}, {1, 2}, {1.0, 2.5}, 0.3);
  ASSERT_EQ(joined.strips.size(), 2u);
  EXPECT_NEAR(joined.strips[1].offset.x(), kTwoPi + 0.3, 1e-12);
  Eigen::MatrixX3d normals(thinNormals.rows() + wideNormals.rows(), 3);
  normals << thinNormals, wideNormals;
  const FlatNavigator navigator(
      joined, {computeCentreline(thin.map.tube.mesh, thin.map.map), turned}, normals);
  for (int k = 0; k < 2; ++k)
  {
    const FlatStrip& strip = joined.strips[k];
    const double radius = k == 0 ? 2.0 : 5.0, axisX = k == 0 ? 0.0 : 100.0;
    for (double a : {0.21, 0.5, 0.93})
    {
      for (double t : {0.1, 0.55, 0.9})
      {
        const Eigen::Vector2d local(a * kTwoPi, strip.from + t * (strip.to - strip.from));
        const auto hit = navigator.hitAtParameter(strip.place(local));
        ASSERT_TRUE(hit.has_value());
        EXPECT_EQ(hit->strip, k);
        EXPECT_LT((hit->local - local).norm(), 1e-9);
        const Eigen::Vector3d centre = navigator.centrelinePoint(*hit);
        EXPECT_NEAR(std::hypot(hit->point.x() - axisX, hit->point.y()), radius, 0.02 * radius);
        EXPECT_NEAR(std::hypot(centre.x() - axisX, centre.y()), 0.0, 0.02 * radius);
        EXPECT_NEAR(centre.z(), hit->point.z(), 0.05 * radius);
        const Eigen::Vector2d back = navigator.parameterOfPoint(hit->point);
        EXPECT_LT((back - strip.place(local)).norm(), 1e-6);
      }
    }
  }
  // The turned strip: its first end (bottom) is the cylinder's second.
  const auto bottom = navigator.hitAtParameter(joined.strips[1].place({1.0, 0.01}));
  ASSERT_TRUE(bottom.has_value());
  EXPECT_NEAR(bottom->point.z(), wideLine.points(wideLine.points.rows() - 1, 2), 0.5);
  // Between the strips, and above the shorter one, nothing.
  EXPECT_FALSE(navigator.hitAtParameter({kTwoPi + 0.15, 1.0}).has_value());
  const double thinTop = joined.strips[0].to - joined.strips[0].from;
  EXPECT_LT(thinTop, joined.length);
  EXPECT_FALSE(navigator.hitAtParameter({1.0, 0.5 * (thinTop + joined.length)}).has_value());
}

// Coverage on a plain cylinder (radius 10, 200 mm) seen from its axis looking along it, a view
// 80 degrees high and 1.25 times as wide, 60 mm deep: the wall from 10 / tan(40) = 11.9 mm
// ahead of a camera to 60 mm ahead is in view (the corners of the view reach nearer), so
// cameras every 10 mm from 0 to 190 mm see the wall from 11.9 mm on: about 94 % of it; looking
// back from the far end as well, all of it. A ring at the near limit by hand: nothing nearer.
TEST(FlatNavigation, CoverageOfACylinderSeenAlongItsAxisIsTheWallAheadInView)
{
  const Unfolded u =
      unfold(phantoms::openCylinder(10.0, 200.0, 96, 201), ParameterizationMethod::Conformal);
  const Centreline line = computeCentreline(u.map.tube.mesh, u.map.map);
  const Eigen::MatrixX3d normals = flatSurfaceNormals(u.flat, vertexNormals(u.map.tube.mesh));
  const FlatNavigator navigator(u.flat, line, normals);
  // The cylinder's axis and which way it runs.
  const Eigen::Vector3d a = line.points.row(0).transpose();
  const Eigen::Vector3d b = line.points.row(line.points.rows() - 1).transpose();
  const Eigen::Vector3d axis = (b - a).normalized();
  std::vector<char> seen;
  CameraPose one;
  one.position = a + 100.0 * axis;
  one.focalPoint = one.position + axis;
  one.viewUp = axis.unitOrthogonal();
  one.viewAngle = 80.0;
  navigator.markSeen(one, 1.25, 60.0, seen);
  double nearest = 1e9, farthest = 0.0;
  for (int v = 0; v < u.flat.plane.vertexCount(); ++v)
  {
    if (seen[v])
    {
      const double z = (u.flat.surface.row(v).transpose() - one.position).dot(axis);
      nearest = std::min(nearest, z);
      farthest = std::max(farthest, z);
    }
  }
  // The view's corners reach nearer than its top and bottom: no nearer than the wall where the
  // diagonal half-angle meets it, 10 / hypot(tan 40, 1.25 tan 40) = 7.4 mm.
  EXPECT_GT(nearest, 7.0);
  EXPECT_LT(nearest, 12.5);
  EXPECT_NEAR(farthest, std::sqrt(60.0 * 60.0 - 100.0), 1.5);
  std::vector<char> forward;
  for (int k = 0; k < 20; ++k)
  {
    CameraPose pose = one;
    pose.position = a + 10.0 * k * axis;
    pose.focalPoint = pose.position + axis;
    navigator.markSeen(pose, 1.25, 60.0, forward);
  }
  const double ahead = navigator.seenShare(forward);
  std::vector<char> both = forward;
  for (int k = 0; k < 20; ++k)
  {
    CameraPose pose = one;
    pose.position = b - 10.0 * k * axis;
    pose.focalPoint = pose.position - axis;
    navigator.markSeen(pose, 1.25, 60.0, both);
  }
  const double all = navigator.seenShare(both);
  std::printf("cylinder coverage: one camera %.1f..%.1f mm ahead, forward %.3f, both %.3f\n",
              nearest, farthest, ahead, all);
  EXPECT_GT(ahead, 0.9);
  EXPECT_LT(ahead, 0.99);
  EXPECT_GT(all, 0.995);
}
