#include "Phantoms/DefectPhantoms.h"

#include "Core/Errors.h"
#include "Mesh/MeshCleaning.h"
#include "Mesh/MeshConnectivity.h"
#include "Mesh/MeshGeometry.h"
#include "Mesh/MeshTopology.h"
#include "Mesh/TubeOrientation.h"
#include "Parameterization/CylindricalMap.h"
#include "Phantoms/TubePhantoms.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <vector>

namespace tubular::phantoms
{

namespace
{

constexpr double kPi = 3.14159265358979323846;

// Angle of p around `axis` through `centre`, measured from `reference`.
double angleAround(const Eigen::Vector3d& p, const Eigen::Vector3d& centre,
                   const Eigen::Vector3d& axis, const Eigen::Vector3d& reference)
{
  const Eigen::Vector3d d = p - centre;
  const Eigen::Vector3d x = reference.normalized();
  const Eigen::Vector3d y = axis.cross(x).normalized();
  return std::atan2(d.dot(y), d.dot(x));
}

// Joins two closed loops of vertices running the same way around `axis` by a band of
// triangles, each triangle advancing along one loop (the band's winding is set later).
void zipLoops(const std::vector<int>& p, const std::vector<int>& q, const Vertices& V,
              const Eigen::Vector3d& centre, const Eigen::Vector3d& axis,
              std::vector<Eigen::Vector3i>& faces)
{
  const Eigen::Vector3d reference = V.row(p[0]).transpose() - centre;
  // Angles that grow along a loop, the first in (-pi, pi].
  const auto unwrapped = [&](const std::vector<int>& loop)
  {
    std::vector<double> t(loop.size());
    for (size_t i = 0; i < loop.size(); ++i)
    {
      double a = angleAround(V.row(loop[i]).transpose(), centre, axis, reference);
      while (i > 0 && a < t[i - 1])
      {
        a += 2.0 * kPi;
      }
      t[i] = a;
    }
    return t;
  };
  const std::vector<double> tp = unwrapped(p);
  const std::vector<double> tq0 = unwrapped(q);
  // Start q at its vertex nearest p[0]'s angle (0).
  size_t start = 0;
  double best = 1e300;
  for (size_t j = 0; j < q.size(); ++j)
  {
    const double d = std::abs(std::remainder(tq0[j], 2.0 * kPi));
    if (d < best)
    {
      best = d;
      start = j;
    }
  }
  std::vector<int> qs(q.size());
  for (size_t j = 0; j < q.size(); ++j)
  {
    qs[j] = q[(start + j) % q.size()];
  }
  const std::vector<double> tq = unwrapped(qs);
  size_t i = 0, j = 0;
  const size_t n = p.size(), m = qs.size();
  while (i < n || j < m)
  {
    const double nextP = i < n ? (i + 1 < n ? tp[i + 1] : tp[0] + 2.0 * kPi) : 1e300;
    const double nextQ = j < m ? (j + 1 < m ? tq[j + 1] : tq[0] + 2.0 * kPi) : 1e300;
    if (nextP <= nextQ)
    {
      faces.emplace_back(p[i % n], p[(i + 1) % n], qs[j % m]);
      ++i;
    }
    else
    {
      faces.emplace_back(p[i % n], qs[(j + 1) % m], qs[j % m]);
      ++j;
    }
  }
}

} // namespace

TriangleMesh withBridge(const TriangleMesh& mesh, const Eigen::Vector3d& a,
                        const Eigen::Vector3d& b, double footRadius, double neckRadius, int rings)
{
  const Eigen::Vector3d axis = (b - a).normalized();
  std::vector<char> keep(mesh.faceCount(), 1);
  for (int f = 0; f < mesh.faceCount(); ++f)
  {
    for (int k = 0; k < 3; ++k)
    {
      const Eigen::Vector3d x = mesh.V.row(mesh.F(f, k)).transpose();
      if ((x - a).norm() < footRadius || (x - b).norm() < footRadius)
      {
        keep[f] = 0;
      }
    }
  }
  TriangleMesh holed;
  holed.V = mesh.V;
  std::vector<Eigen::Vector3i> faces;
  for (int f = 0; f < mesh.faceCount(); ++f)
  {
    if (keep[f])
    {
      faces.emplace_back(mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2));
    }
  }
  holed.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f)
  {
    holed.F.row(static_cast<Eigen::Index>(f)) = faces[f].transpose();
  }
  const auto loops = boundaryLoops(holed, buildConnectivity(holed));
  std::array<std::vector<int>, 2> holes;
  for (const auto& loop : loops)
  {
    const Eigen::Vector3d c = loopCentroid(holed, loop);
    for (int e = 0; e < 2; ++e)
    {
      if ((c - (e == 0 ? a : b)).norm() < 2.0 * footRadius && holes[e].empty())
      {
        holes[e] = loop;
      }
    }
  }
  if (holes[0].empty() || holes[1].empty())
  {
    throw InvalidInputError("the bridge's feet do not cut a hole each into the surface");
  }
  // The holes' loops run the same way around the bridge's axis.
  const Eigen::Vector3d ca = loopCentroid(holed, holes[0]), cb = loopCentroid(holed, holes[1]);
  const Eigen::Vector3d reference = axis.unitOrthogonal();
  const auto sense = [&](const std::vector<int>& loop, const Eigen::Vector3d& c)
  {
    double total = 0.0;
    for (size_t i = 0; i < loop.size(); ++i)
    {
      total += std::remainder(
          angleAround(holed.V.row(loop[(i + 1) % loop.size()]).transpose(), c, axis, reference) -
              angleAround(holed.V.row(loop[i]).transpose(), c, axis, reference),
          2.0 * kPi);
    }
    return total;
  };
  for (int e = 0; e < 2; ++e)
  {
    if (sense(holes[e], e == 0 ? ca : cb) < 0.0)
    {
      std::reverse(holes[e].begin(), holes[e].end());
    }
  }
  // Rings of the bridge between the two feet, an hourglass: footRadius at the walls (slightly
  // off them), neckRadius halfway.
  const int around = std::max(8, static_cast<int>(std::min(holes[0].size(), holes[1].size())));
  std::vector<Eigen::Vector3d> points;
  for (int v = 0; v < holed.vertexCount(); ++v)
  {
    points.push_back(holed.V.row(v).transpose());
  }
  const Eigen::Vector3d x = reference;
  const Eigen::Vector3d y = axis.cross(x).normalized();
  std::vector<std::vector<int>> bridgeRings;
  for (int r = 0; r < rings; ++r)
  {
    const double t = 0.06 + 0.88 * r / (rings - 1.0);
    const double u = std::abs(2.0 * t - 1.0);
    const double radius = neckRadius + (0.8 * footRadius - neckRadius) * u * u;
    const Eigen::Vector3d centre = ca + t * (cb - ca);
    std::vector<int> ring;
    for (int k = 0; k < around; ++k)
    {
      const double phi = 2.0 * kPi * (k + 0.5 * r) / around;
      ring.push_back(static_cast<int>(points.size()));
      points.push_back(centre + radius * (std::cos(phi) * x + std::sin(phi) * y));
    }
    bridgeRings.push_back(ring);
  }
  TriangleMesh out;
  out.V.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (size_t v = 0; v < points.size(); ++v)
  {
    out.V.row(static_cast<Eigen::Index>(v)) = points[v].transpose();
  }
  std::vector<Eigen::Vector3i> added;
  zipLoops(holes[0], bridgeRings.front(), out.V, ca, axis, added);
  for (int r = 0; r + 1 < rings; ++r)
  {
    zipLoops(bridgeRings[r], bridgeRings[r + 1], out.V, ca + (cb - ca) * (r + 0.5) / rings, axis,
             added);
  }
  zipLoops(bridgeRings.back(), holes[1], out.V, cb, axis, added);
  // The band's faces: wound like the input's faces at the first hole's rim, then along.
  out.F.resize(static_cast<Eigen::Index>(faces.size() + added.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f)
  {
    out.F.row(static_cast<Eigen::Index>(f)) = faces[f].transpose();
  }
  for (size_t f = 0; f < added.size(); ++f)
  {
    out.F.row(static_cast<Eigen::Index>(faces.size() + f)) = added[f].transpose();
  }
  // Orient every face as the input's (the band was wound by the loops' sense only).
  const TopologyReport before = analyzeTopology(out);
  if (!before.orientable || before.nonManifoldEdgeCount > 0)
  {
    throw InvalidInputError("the bridge could not be joined to the surface");
  }
  const Eigen::Vector3d firstNormal = [&]
  {
    const Eigen::Vector3d p0 = out.V.row(out.F(0, 0)), p1 = out.V.row(out.F(0, 1)),
                          p2 = out.V.row(out.F(0, 2));
    return Eigen::Vector3d((p1 - p0).cross(p2 - p0));
  }();
  orientOutward(out);
  const Eigen::Vector3d p0 = out.V.row(out.F(0, 0)), p1 = out.V.row(out.F(0, 1)),
                        p2 = out.V.row(out.F(0, 2));
  if ((p1 - p0).cross(p2 - p0).dot(firstNormal) < 0.0)
  {
    out.F.col(1).swap(out.F.col(2));
  }
  return removeUnusedVertices(out).mesh; // the holes' inner vertices
}

TriangleMesh withCappedEnds(const TriangleMesh& mesh)
{
  const auto loops = boundaryLoops(mesh, buildConnectivity(mesh));
  TriangleMesh out;
  int vertices = mesh.vertexCount(), faces = mesh.faceCount();
  for (const auto& loop : loops)
  {
    vertices += 1;
    faces += static_cast<int>(loop.size());
  }
  out.V.resize(vertices, 3);
  out.F.resize(faces, 3);
  out.V.topRows(mesh.vertexCount()) = mesh.V;
  out.F.topRows(mesh.faceCount()) = mesh.F;
  int v = mesh.vertexCount(), f = mesh.faceCount();
  for (const auto& loop : loops)
  {
    out.V.row(v) = loopCentroid(mesh, loop).transpose();
    for (size_t i = 0; i < loop.size(); ++i)
    {
      out.F.row(f++) << loop[(i + 1) % loop.size()], loop[i], v;
    }
    ++v;
  }
  return out;
}

TriangleMesh colonWithTouchingFolds(const ColonSpec& spec, bool closed, double neckRadius,
                                    std::array<Eigen::Vector3d, 2>* bridgeEnds)
{
  const ColonPhantom colon = colonPhantom(spec);
  // A fold crest halfway along (cos(2 pi s L / spacing) = 1) and the wall across from it.
  const double fold = std::round(0.5 * spec.length / spec.foldSpacing);
  const double s = fold * spec.foldSpacing / spec.length;
  const int ring = static_cast<int>(std::round(s * (colon.along - 1)));
  const Eigen::Vector3d a = colon.mesh.V.row(ring * colon.around).transpose();
  const Eigen::Vector3d b = colon.mesh.V.row(ring * colon.around + colon.around / 2).transpose();
  if (bridgeEnds)
  {
    *bridgeEnds = {a, b};
  }
  const double foot = std::max(3.0, 2.5 * meanEdgeLength(colon.mesh));
  TriangleMesh bridged = withBridge(colon.mesh, a, b, foot, neckRadius);
  return closed ? withCappedEnds(bridged) : bridged;
}

TriangleMesh withoutOneRing(const TriangleMesh& mesh, int v)
{
  std::vector<int> rows;
  for (int f = 0; f < mesh.faceCount(); ++f)
  {
    if (mesh.F(f, 0) != v && mesh.F(f, 1) != v && mesh.F(f, 2) != v)
    {
      rows.push_back(f);
    }
  }
  TriangleMesh result;
  result.V = mesh.V;
  result.F.resize(static_cast<Eigen::Index>(rows.size()), 3);
  for (size_t i = 0; i < rows.size(); ++i)
  {
    result.F.row(static_cast<Eigen::Index>(i)) = mesh.F.row(rows[i]);
  }
  return result;
}

TriangleMesh cylinderWithSideHole()
{
  const int around = 16, along = 12;
  const TriangleMesh cylinder = openCylinder(1.0, 4.0, around, along);
  return withoutOneRing(cylinder, (along / 2) * around + 3);
}

TriangleMesh torus(double major, double minor, int around, int along)
{
  TriangleMesh mesh;
  mesh.V.resize(static_cast<Eigen::Index>(around) * along, 3);
  for (int j = 0; j < along; ++j)
  {
    const double phi = kTwoPi * j / along;
    for (int i = 0; i < around; ++i)
    {
      const double theta = kTwoPi * i / around;
      const double r = major + minor * std::cos(theta);
      mesh.V.row(j * around + i) << r * std::cos(phi), r * std::sin(phi), minor * std::sin(theta);
    }
  }
  mesh.F.resize(static_cast<Eigen::Index>(2) * around * along, 3);
  int f = 0;
  for (int j = 0; j < along; ++j)
  {
    for (int i = 0; i < around; ++i)
    {
      const int a = j * around + i, b = j * around + (i + 1) % around;
      const int c = ((j + 1) % along) * around + (i + 1) % around,
                d = ((j + 1) % along) * around + i;
      mesh.F.row(f++) << a, d, c;
      mesh.F.row(f++) << a, c, b;
    }
  }
  return mesh;
}

TriangleMesh torusWithTwoHoles()
{
  const int around = 24, along = 48;
  return withoutOneRing(withoutOneRing(torus(3.0, 1.0, around, along), 0), (along / 2) * around);
}

TriangleMesh cylinderWithFin()
{
  TriangleMesh mesh = openCylinder(1.0, 4.0, 16, 12);
  const int a = mesh.F(100, 0), b = mesh.F(100, 1);
  TriangleMesh fin;
  fin.V.resize(mesh.vertexCount() + 1, 3);
  fin.V.topRows(mesh.vertexCount()) = mesh.V;
  fin.V.row(mesh.vertexCount()) = 0.5 * (mesh.V.row(a) + mesh.V.row(b)) * 2.0;
  fin.F.resize(mesh.faceCount() + 1, 3);
  fin.F.topRows(mesh.faceCount()) = mesh.F;
  fin.F.row(mesh.faceCount()) << a, b, mesh.vertexCount();
  return fin;
}

TriangleMesh twoCylinders()
{
  const TriangleMesh one = openCylinder(1.0, 4.0, 16, 12);
  TriangleMesh both;
  both.V.resize(2 * one.vertexCount(), 3);
  both.V.topRows(one.vertexCount()) = one.V;
  both.V.bottomRows(one.vertexCount()) = one.V;
  both.V.bottomRows(one.vertexCount()).col(0).array() += 5.0;
  both.F.resize(2 * one.faceCount(), 3);
  both.F.topRows(one.faceCount()) = one.F;
  both.F.bottomRows(one.faceCount()) = one.F.array() + one.vertexCount();
  return both;
}

} // namespace tubular::phantoms
