#include "Detection/PolypDetection.h"

#include "Core/Errors.h"
#include "Mesh/MeshConnectivity.h"
#include "Mesh/MeshTopology.h"
#include "Mesh/TubeOrientation.h"
#include "Unfolding/ShadingNormals.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <limits>
#include <numeric>

namespace tubular
{

namespace
{

// Vertex neighbours along edges.
struct Adjacency
{
  std::vector<int> offsets, neighbours;
};

Adjacency adjacency(const MeshConnectivity& c, int vertices)
{
  Adjacency a;
  a.offsets.assign(vertices + 1, 0);
  for (int v = 0; v < vertices; ++v)
  {
    a.offsets[v + 1] = a.offsets[v] + (c.vertexEdgeOffsets[v + 1] - c.vertexEdgeOffsets[v]);
  }
  a.neighbours.resize(a.offsets.back());
  for (int v = 0; v < vertices; ++v)
  {
    for (int k = c.vertexEdgeOffsets[v]; k < c.vertexEdgeOffsets[v + 1]; ++k)
    {
      a.neighbours[a.offsets[v] + (k - c.vertexEdgeOffsets[v])] =
          c.otherVertex(c.vertexEdges[k], v);
    }
  }
  return a;
}

// The vertices within `radius` (mm) of `centre`, reached along edges without leaving the ball
// (a thin fold's other side is not reached through the lumen).
class BallGatherer
{
public:
  BallGatherer(const TriangleMesh& mesh, const Adjacency& adjacency)
      : mesh_(mesh), adjacency_(adjacency), stamp_(mesh.vertexCount(), 0)
  {
  }

  const std::vector<int>& gather(int centre, double radius)
  {
    ++mark_;
    found_.clear();
    found_.push_back(centre);
    stamp_[centre] = mark_;
    const Eigen::RowVector3d c = mesh_.V.row(centre);
    const double r2 = radius * radius;
    for (size_t i = 0; i < found_.size(); ++i)
    {
      const int u = found_[i];
      for (int k = adjacency_.offsets[u]; k < adjacency_.offsets[u + 1]; ++k)
      {
        const int w = adjacency_.neighbours[k];
        if (stamp_[w] != mark_ && (mesh_.V.row(w) - c).squaredNorm() <= r2)
        {
          stamp_[w] = mark_;
          found_.push_back(w);
        }
      }
    }
    return found_;
  }

private:
  const TriangleMesh& mesh_;
  const Adjacency& adjacency_;
  std::vector<int> stamp_;
  int mark_ = 0;
  std::vector<int> found_;
};

// z = a x^2 + b x y + c y^2 + d x + e y + f, fitted by weighted least squares.
using Quadric = Eigen::Matrix<double, 6, 1>;

bool fitQuadric(const std::vector<Eigen::Vector3d>& points, const std::vector<double>& weights,
                Quadric& q)
{
  if (points.size() < 8)
  {
    return false;
  }
  Eigen::Matrix<double, 6, 6> normal = Eigen::Matrix<double, 6, 6>::Zero();
  Quadric rhs = Quadric::Zero();
  for (size_t i = 0; i < points.size(); ++i)
  {
    const double x = points[i].x(), y = points[i].y();
    Quadric row;
    row << x * x, x * y, y * y, x, y, 1.0;
    normal.noalias() += weights[i] * row * row.transpose();
    rhs.noalias() += weights[i] * points[i].z() * row;
  }
  Eigen::LDLT<Eigen::Matrix<double, 6, 6>> solver(normal);
  if (solver.info() != Eigen::Success)
  {
    return false;
  }
  q = solver.solve(rhs);
  return q.allFinite();
}

double evaluate(const Quadric& q, double x, double y)
{
  return q[0] * x * x + q[1] * x * y + q[2] * y * y + q[3] * x + q[4] * y + q[5];
}

// A quadric made wall-like: the wall seen from inside the lumen curves towards it (concave,
// z = y^2 / (2 R) around a tube of radius R >= 10 mm) or is nearly flat; a quadric that bulges
// (negative curvature) between the folds around a polyp would put the wall under it too low.
// The quadratic part's principal values are clamped to [-1 / (2 * 100 mm), 1 / (2 * 10 mm)]
// and the plane part fitted again.
bool fitWall(const std::vector<Eigen::Vector3d>& points, Quadric& q)
{
  const std::vector<double> ones(points.size(), 1.0);
  if (!fitQuadric(points, ones, q))
  {
    return false;
  }
  Eigen::Matrix2d hessian;
  hessian << q[0], 0.5 * q[1], 0.5 * q[1], q[2];
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(hessian);
  const Eigen::Vector2d values = solver.eigenvalues().cwiseMax(-0.005).cwiseMin(0.05);
  const Eigen::Matrix2d clamped =
      solver.eigenvectors() * values.asDiagonal() * solver.eigenvectors().transpose();
  q[0] = clamped(0, 0);
  q[1] = 2.0 * clamped(0, 1);
  q[2] = clamped(1, 1);
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points)
  {
    const Eigen::Vector3d row(p.x(), p.y(), 1.0);
    const double z = p.z() - (q[0] * p.x() * p.x() + q[1] * p.x() * p.y() + q[2] * p.y() * p.y());
    normal.noalias() += row * row.transpose();
    rhs += z * row;
  }
  const Eigen::Vector3d plane = normal.ldlt().solve(rhs);
  if (!plane.allFinite())
  {
    return false;
  }
  q[3] = plane[0];
  q[4] = plane[1];
  q[5] = plane[2];
  return true;
}

// Principal curvatures (k1 >= k2) at (0, 0) of z = q(x, y), positive where the surface bulges
// towards +z (its points around lie below the tangent plane).
std::pair<double, double> principalCurvatures(const Quadric& q)
{
  const double zx = q[3], zy = q[4], zxx = 2.0 * q[0], zxy = q[1], zyy = 2.0 * q[2];
  const double E = 1.0 + zx * zx, F = zx * zy, G = 1.0 + zy * zy;
  const double g = std::sqrt(1.0 + zx * zx + zy * zy);
  const double L = zxx / g, M = zxy / g, N = zyy / g;
  const double det = E * G - F * F;
  const double mean = (E * N + G * L - 2.0 * F * M) / (2.0 * det);
  const double gauss = (L * N - M * M) / det;
  const double root = std::sqrt(std::max(0.0, mean * mean - gauss));
  // The fitted z rises where the surface curves towards +z: a cap (bulging towards +z) has
  // z < 0 around its top, so its curvatures here are negative; turned to positive.
  return {-(mean - root), -(mean + root)};
}

// Each connected part oriented out of the lumen it encloses on its own (the segments of a
// collapsed colon are separate parts).
void orientEachPartOutward(TriangleMesh& mesh)
{
  const std::vector<int> part = vertexComponents(mesh);
  const int parts = part.empty() ? 0 : *std::max_element(part.begin(), part.end()) + 1;
  if (parts <= 1)
  {
    orientOutward(mesh);
    return;
  }
  std::vector<std::vector<int>> faces(parts);
  for (int f = 0; f < mesh.faceCount(); ++f)
  {
    const int p = part[mesh.F(f, 0)];
    if (p >= 0)
    {
      faces[p].push_back(f);
    }
  }
  std::vector<int> local(mesh.vertexCount(), -1);
  for (int p = 0; p < parts; ++p)
  {
    TriangleMesh piece;
    std::vector<int> global;
    piece.F.resize(static_cast<Eigen::Index>(faces[p].size()), 3);
    for (size_t i = 0; i < faces[p].size(); ++i)
    {
      for (int k = 0; k < 3; ++k)
      {
        const int v = mesh.F(faces[p][i], k);
        if (local[v] < 0)
        {
          local[v] = static_cast<int>(global.size());
          global.push_back(v);
        }
        piece.F(static_cast<Eigen::Index>(i), k) = local[v];
      }
    }
    piece.V.resize(static_cast<Eigen::Index>(global.size()), 3);
    for (size_t i = 0; i < global.size(); ++i)
    {
      piece.V.row(static_cast<Eigen::Index>(i)) = mesh.V.row(global[i]);
    }
    orientOutward(piece);
    for (size_t i = 0; i < faces[p].size(); ++i)
    {
      for (int k = 0; k < 3; ++k)
      {
        mesh.F(faces[p][i], k) = global[piece.F(static_cast<Eigen::Index>(i), k)];
      }
    }
  }
}

double smoothstep(double x, double from, double to)
{
  const double t = std::clamp((x - from) / (to - from), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

// How well the base's diameter is measured (mm).
constexpr double kSizeUncertainty = 1.0;

// Seed and growth thresholds by sensitivity level (see detectPolyps for why).
struct Thresholds
{
  double seedShapeIndex, seedCurvedness, maximumElongation;
};

Thresholds thresholdsFor(int sensitivity)
{
  switch (sensitivity)
  {
  case 1:
    return {0.9, 0.08, 1.8};
  case 3:
    return {0.8, 0.06, 2.6};
  default:
    return {0.85, 0.07, 2.2};
  }
}

// Area of the part of triangle (a, b, c) (in the plane, with heights ha, hb, hc) where the
// linearly interpolated height exceeds `level`.
double areaAbove(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                 double ha, double hb, double hc, double level)
{
  std::vector<Eigen::Vector2d> polygon;
  const Eigen::Vector2d p[3] = {a, b, c};
  const double h[3] = {ha - level, hb - level, hc - level};
  for (int i = 0; i < 3; ++i)
  {
    const int j = (i + 1) % 3;
    if (h[i] > 0.0)
    {
      polygon.push_back(p[i]);
    }
    if ((h[i] > 0.0) != (h[j] > 0.0))
    {
      const double t = h[i] / (h[i] - h[j]);
      polygon.push_back(p[i] + t * (p[j] - p[i]));
    }
  }
  double area = 0.0;
  for (size_t i = 0; i < polygon.size(); ++i)
  {
    const Eigen::Vector2d& u = polygon[i];
    const Eigen::Vector2d& v = polygon[(i + 1) % polygon.size()];
    area += 0.5 * (u.x() * v.y() - u.y() * v.x());
  }
  return std::abs(area);
}

} // namespace

namespace
{

SurfaceCurvature curvatureAlong(const TriangleMesh& mesh, const Eigen::MatrixX3d& normals,
                                double radius, const Adjacency& neighbours)
{
  const int n = mesh.vertexCount();
  BallGatherer ball(mesh, neighbours);
  SurfaceCurvature c;
  c.k1 = Eigen::VectorXd::Zero(n);
  c.k2 = Eigen::VectorXd::Zero(n);
  std::vector<Eigen::Vector3d> local;
  std::vector<double> weights;
  for (int v = 0; v < n; ++v)
  {
    const Eigen::Vector3d normal = normals.row(v).transpose();
    if (!(normal.norm() > 0.5))
    {
      continue;
    }
    const Eigen::Vector3d t1 = normal.unitOrthogonal(), t2 = normal.cross(t1);
    const Eigen::Vector3d origin = mesh.V.row(v).transpose();
    local.clear();
    weights.clear();
    for (int w : ball.gather(v, radius))
    {
      if (normals.row(w).dot(normal.transpose()) < 0.2)
      {
        continue; // the other side of a thin fold
      }
      const Eigen::Vector3d d = mesh.V.row(w).transpose() - origin;
      local.emplace_back(d.dot(t1), d.dot(t2), d.dot(normal));
      weights.push_back(std::exp(-d.squaredNorm() / (radius * radius)));
    }
    Quadric q;
    if (fitQuadric(local, weights, q))
    {
      const auto [k1, k2] = principalCurvatures(q);
      c.k1[v] = k1;
      c.k2[v] = k2;
    }
  }
  c.shapeIndex.resize(n);
  c.curvedness.resize(n);
  for (int v = 0; v < n; ++v)
  {
    const double k1 = c.k1[v], k2 = c.k2[v];
    c.shapeIndex[v] = (k1 == 0.0 && k2 == 0.0) ? 0.0 : (2.0 / M_PI) * std::atan2(k1 + k2, k1 - k2);
    c.curvedness[v] = std::sqrt(0.5 * (k1 * k1 + k2 * k2));
  }
  return c;
}

} // namespace

SurfaceCurvature surfaceCurvature(const TriangleMesh& mesh, const Eigen::MatrixX3d& normals,
                                  double radius)
{
  return curvatureAlong(mesh, normals, radius,
                        adjacency(buildConnectivity(mesh), mesh.vertexCount()));
}

PolypDetection detectPolyps(const TriangleMesh& input, const PolypDetectionOptions& options)
{
  using Clock = std::chrono::steady_clock;
  if (input.faceCount() == 0)
  {
    throw InvalidInputError("the surface has no faces");
  }
  if (!(options.minimumSize >= 0.0) || options.sensitivity < 1 || options.sensitivity > 3 ||
      !(options.curvatureRadius >= 0.0))
  {
    throw InvalidInputError("the minimum size must be 0 mm or more, the sensitivity 1, 2 or 3 "
                            "and the curvature radius 0 (automatic) or more");
  }
  // One set of tables for the whole run: turning faces over leaves edges and incidences as they
  // are.
  const MeshConnectivity connectivity = buildConnectivity(input);
  const Adjacency neighbours = adjacency(connectivity, input.vertexCount());
  const TopologyReport topology = analyzeTopology(input, connectivity);
  if (topology.nonManifoldEdgeCount > 0 || !topology.orientable)
  {
    throw InvalidInputError("the surface is not an orientable manifold (" +
                            std::to_string(topology.nonManifoldEdgeCount) +
                            " non-manifold edges): repair it first");
  }
  PolypDetection result;
  auto stageStart = Clock::now();
  const auto stage = [&](const std::string& name, double fraction)
  {
    const auto now = Clock::now();
    result.stageSeconds.emplace_back(name, std::chrono::duration<double>(now - stageStart).count());
    stageStart = now;
    if (options.progress)
    {
      options.progress(fraction, name);
    }
  };
  const auto report = [&](double fraction, const std::string& name)
  {
    if (options.progress)
    {
      options.progress(fraction, name);
    }
  };

  // Normals into the lumen: the surface oriented out of the lumen it encloses (closed at its
  // openings), then turned.
  report(0.0, "orienting");
  TriangleMesh mesh = input;
  orientEachPartOutward(mesh);
  const Eigen::MatrixX3d inward = -vertexNormals(mesh);
  stage("orienting", 0.05);

  // The curvature at the scale of polyps: a quadric over 2.5 mm, wider than mesh noise and the
  // terracing of a segmented surface (about a voxel, 0.8 mm), narrower than the dome of the
  // smallest polyp reported (6 mm across).
  const double radius = options.curvatureRadius > 0.0 ? options.curvatureRadius : 2.5;
  report(0.05, "curvature");
  result.curvature = curvatureAlong(mesh, inward, radius, neighbours);
  const Eigen::VectorXd& si = result.curvature.shapeIndex;
  const Eigen::VectorXd& cv = result.curvature.curvedness;
  stage("curvature", 0.6);

  // Likelihood: cap-like (shape index from 0.55, a rounded ridge, to 0.9, nearly a cap) and
  // curved (from 0.04 /mm, the wall of a 25 mm lumen, to 0.09 /mm, a dome of 11 mm radius: a
  // flat 12 mm polyp).
  const int n = mesh.vertexCount();
  result.likelihood.resize(n);
  for (int v = 0; v < n; ++v)
  {
    result.likelihood[v] = smoothstep(si[v], 0.55, 0.9) * smoothstep(cv[v], 0.04, 0.09);
  }

  // Regions: seeds (cap-like and curved enough, by the sensitivity) grown through vertices that
  // are still dome-like (shape index >= 0.6, above a ridge's 0.5, curvedness >= 0.05 /mm).
  const Thresholds thresholds = thresholdsFor(options.sensitivity);
  std::vector<int> regionOf(n, -1);
  std::vector<std::vector<int>> regions;
  for (int v = 0; v < n; ++v)
  {
    if (regionOf[v] >= 0 || si[v] < thresholds.seedShapeIndex || cv[v] < thresholds.seedCurvedness)
    {
      continue;
    }
    const int id = static_cast<int>(regions.size());
    regions.emplace_back();
    std::deque<int> queue{v};
    regionOf[v] = id;
    while (!queue.empty())
    {
      const int u = queue.front();
      queue.pop_front();
      regions.back().push_back(u);
      for (int k = neighbours.offsets[u]; k < neighbours.offsets[u + 1]; ++k)
      {
        const int w = neighbours.neighbours[k];
        if (regionOf[w] < 0 && si[w] >= 0.6 && cv[w] >= 0.05)
        {
          regionOf[w] = id;
          queue.push_back(w);
        }
      }
    }
  }
  result.regions = static_cast<int>(regions.size());
  stage("cap-like regions", 0.7);

  // The openings: a cut rim is no wall to measure against.
  std::vector<int> rim;
  for (int e = 0; e < connectivity.edgeCount(); ++e)
  {
    if (connectivity.isBoundaryEdge(e))
    {
      rim.push_back(connectivity.edges[e][0]);
    }
  }

  // Each region measured against the wall around it.
  BallGatherer ball(mesh, neighbours);

  std::vector<PolypCandidate> candidates;
  std::vector<double> height(n, 0.0);
  std::vector<int> inRaised(n, 0);
  int raisedMark = 0;
  for (size_t r = 0; r < regions.size(); ++r)
  {
    if (r % 16 == 0)
    {
      report(0.7 + 0.25 * r / std::max<size_t>(1, regions.size()), "measuring candidates");
    }
    const std::vector<int>& region = regions[r];
    Eigen::Vector3d normal = Eigen::Vector3d::Zero(), centre = Eigen::Vector3d::Zero();
    for (int v : region)
    {
      normal += inward.row(v).transpose();
      centre += mesh.V.row(v).transpose();
    }
    normal.normalize();
    centre /= static_cast<double>(region.size());
    int apex = region.front();
    for (int v : region)
    {
      if ((mesh.V.row(v).transpose() - centre).dot(normal) >
          (mesh.V.row(apex).transpose() - centre).dot(normal))
      {
        apex = v;
      }
    }
    const Eigen::Vector3d origin = mesh.V.row(apex).transpose();
    const Eigen::Vector3d t1 = normal.unitOrthogonal(), t2 = normal.cross(t1);
    // The wall is read on a ring just outside the dome: the cap-like region covers most of a
    // dome (its base's rounded edge is not cap-like), so the ring starts at 1.5 times its
    // reach plus 1 mm (4.5 to 9 mm) and is 3.5 mm wide; farther out, folds take over.
    double reach = 0.0;
    for (int v : region)
    {
      const Eigen::Vector3d d = mesh.V.row(v).transpose() - mesh.V.row(apex).transpose();
      reach = std::max(reach, (d - d.dot(normal) * normal).norm());
    }
    const double ringInner = std::clamp(1.5 * reach + 1.0, 4.5, 9.0);
    const double ringOuter = ringInner + 3.5;
    const std::vector<int> patch = ball.gather(apex, ringOuter);
    std::vector<Eigen::Vector3d> local(patch.size());
    for (size_t i = 0; i < patch.size(); ++i)
    {
      const Eigen::Vector3d d = mesh.V.row(patch[i]).transpose() - origin;
      local[i] = {d.dot(t1), d.dot(t2), d.dot(normal)};
    }
    // The wall: a quadric through the ring, refitted without what stands
    // more than 0.25 mm above it until it rests on the ring's lower envelope (folds and teniae
    // rise into the lumen; the wall does not).
    std::vector<Eigen::Vector3d> ring;
    for (size_t i = 0; i < patch.size(); ++i)
    {
      const double planar = std::hypot(local[i].x(), local[i].y());
      if (planar >= ringInner && inward.row(patch[i]).dot(normal.transpose()) > 0.2)
      {
        ring.push_back(local[i]);
      }
    }
    Quadric wall;
    bool fitted = false;
    for (int pass = 0; pass < 8; ++pass)
    {
      if (!fitWall(ring, wall))
      {
        break;
      }
      fitted = true;
      std::vector<Eigen::Vector3d> kept;
      for (const Eigen::Vector3d& p : ring)
      {
        const double residual = p.z() - evaluate(wall, p.x(), p.y());
        if (residual < 0.25 && residual > -3.0)
        {
          kept.push_back(p);
        }
      }
      if (kept.size() == ring.size() || kept.size() < 12)
      {
        break;
      }
      ring = std::move(kept);
    }
    if (!fitted || ring.size() < 12)
    {
      ++result.notIsolated;
      result.dropped.emplace_back(mesh.V.row(apex).transpose(), "no wall around it");
      continue;
    }
    // Heights above the wall; the top is the cap-like region's highest point (a fold beside it
    // may stand higher).
    for (size_t i = 0; i < patch.size(); ++i)
    {
      height[patch[i]] = local[i].z() - evaluate(wall, local[i].x(), local[i].y());
    }
    int top = -1;
    for (size_t i = 0; i < patch.size(); ++i)
    {
      if (regionOf[patch[i]] == static_cast<int>(r) &&
          (top < 0 || height[patch[i]] > height[patch[top]]))
      {
        top = static_cast<int>(i);
      }
    }
    if (top < 0)
    {
      ++result.notIsolated;
      result.dropped.emplace_back(mesh.V.row(apex).transpose(), "no top");
      continue;
    }
    const double topHeight = height[patch[top]];
    // The hill: what is reached from the top going down (0.01 mm of noise allowed), above a
    // quarter of its height (and 0.3 mm: how well a quadric follows a folded wall); a fold
    // beside it rises again beyond the saddle between them and is not taken.
    const double level = std::max(0.3, 0.4 * topHeight);
    ++raisedMark;
    std::vector<int> raised{patch[top]};
    inRaised[patch[top]] = raisedMark;
    bool reachesRing = false;
    // Local coordinates by vertex for the raised region.
    std::vector<std::pair<int, size_t>> order;
    {
      // Map vertex -> index in patch, through a sorted copy.
      order.reserve(patch.size());
      for (size_t i = 0; i < patch.size(); ++i)
      {
        order.emplace_back(patch[i], i);
      }
      std::sort(order.begin(), order.end());
    }
    const auto indexOf = [&order](int v) -> long
    {
      const auto it = std::lower_bound(order.begin(), order.end(), std::make_pair(v, size_t(0)));
      return it != order.end() && it->first == v ? static_cast<long>(it->second) : -1L;
    };
    for (size_t i = 0; i < raised.size(); ++i)
    {
      const int u = raised[i];
      for (int k = neighbours.offsets[u]; k < neighbours.offsets[u + 1]; ++k)
      {
        const int w = neighbours.neighbours[k];
        if (inRaised[w] == raisedMark)
        {
          continue;
        }
        const long j = indexOf(w);
        if (j < 0)
        {
          reachesRing = true; // left the patch
          continue;
        }
        if (height[w] > level && height[w] <= height[u] + 0.01)
        {
          inRaised[w] = raisedMark;
          raised.push_back(w);
          if (std::hypot(local[j].x(), local[j].y()) >= ringInner)
          {
            reachesRing = true;
          }
        }
      }
    }
    // Where the hill's descent stopped: at its base all around for a polyp; at a saddle still
    // above half its height where it is the end of a fold or a bump on a ridge, which goes on
    // beyond (rising again).
    int stops = 0, saddle = 0;
    for (int u : raised)
    {
      for (int k = neighbours.offsets[u]; k < neighbours.offsets[u + 1]; ++k)
      {
        const int w = neighbours.neighbours[k];
        if (inRaised[w] != raisedMark && indexOf(w) >= 0)
        {
          ++stops;
          saddle += height[w] > 0.5 * topHeight;
        }
      }
    }
    if (reachesRing || saddle > 0.1 * stops)
    {
      ++result.notIsolated; // a fold or a tenia running on, or more than the detector's scale
      result.dropped.emplace_back(mesh.V.row(apex).transpose(),
                                  reachesRing ? "not isolated: runs on to the ring"
                                              : "not isolated: a saddle above half its height");
      continue;
    }
    // Size: the hill's area above 30 % of its height (faces clipped there; above the wall
    // model's errors near the base, below the top's), r = sqrt(area / pi); a spherical cap of
    // base radius a and height h is r^2 = (1 - f) (a^2 + f h^2) wide at the fraction f of its
    // height, so a = sqrt(r^2 / 0.7 - 0.3 h^2).
    double area = 0.0;
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    Eigen::Matrix2d second = Eigen::Matrix2d::Zero();
    std::vector<int> faces;
    for (int u : raised)
    {
      for (int k = connectivity.vertexFaceOffsets[u]; k < connectivity.vertexFaceOffsets[u + 1];
           ++k)
      {
        faces.push_back(connectivity.vertexFaces[k]);
      }
    }
    std::sort(faces.begin(), faces.end());
    faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
    for (int f : faces)
    {
      Eigen::Vector2d p[3];
      double h[3];
      bool known = true;
      for (int k = 0; k < 3; ++k)
      {
        const long j = indexOf(mesh.F(f, k));
        if (j < 0)
        {
          known = false;
          break;
        }
        p[k] = local[j].head<2>();
        h[k] = height[mesh.F(f, k)];
      }
      if (!known)
      {
        continue;
      }
      const double a = areaAbove(p[0], p[1], p[2], h[0], h[1], h[2], 0.3 * topHeight);
      const Eigen::Vector2d c = (p[0] + p[1] + p[2]) / 3.0;
      area += a;
      mean += a * c;
      second += a * c * c.transpose();
    }
    if (!(area > 0.0))
    {
      ++result.tooFlat;
      result.dropped.emplace_back(mesh.V.row(apex).transpose(), "flat");
      continue;
    }
    mean /= area;
    const Eigen::Matrix2d covariance = second / area - mean * mean.transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> moments(covariance);
    const double low = std::max(moments.eigenvalues()[0], 1e-12);
    const double high = std::max(moments.eigenvalues()[1], low);
    PolypCandidate candidate;
    candidate.topVertex = patch[top];
    candidate.top = mesh.V.row(patch[top]).transpose();
    candidate.inward = normal;
    candidate.height = topHeight;
    candidate.size =
        2.0 * std::sqrt(std::max(area / M_PI, area / M_PI / 0.7 - 0.3 * topHeight * topHeight));
    candidate.elongation = std::sqrt(high / low);
    candidate.region = raised;
    double nearest = std::numeric_limits<double>::infinity();
    for (int v : rim)
    {
      nearest = std::min(nearest, (mesh.V.row(v).transpose() - candidate.top).norm());
    }
    // Openings: within 10 mm of a cut rim the wall is not whole around the candidate.
    if (nearest < 10.0)
    {
      ++result.nearAnOpening;
      result.dropped.emplace_back(mesh.V.row(apex).transpose(), "at an opening");
      continue;
    }
    // Elongated: a fold's or a tenia's stretch of ridge, not a dome (a round base is 1).
    if (candidate.elongation > thresholds.maximumElongation)
    {
      ++result.elongated;
      result.dropped.emplace_back(mesh.V.row(apex).transpose(), "elongated");
      continue;
    }
    // Flat: a sessile polyp stands at least about a third of its radius high; lower bumps are
    // the wall's undulation (and 0.8 mm is about a voxel of CT colonography).
    if (candidate.height < std::max(0.8, 0.15 * candidate.size))
    {
      ++result.tooFlat;
      result.dropped.emplace_back(mesh.V.row(apex).transpose(), "flat");
      continue;
    }
    // The size is measured to about a millimetre (on the phantoms from 1.1 mm under to 1.6 mm
    // over): a candidate is dropped only when it measures more than 1 mm under the minimum, so
    // that a 6 mm polyp measured 5.4 mm is still shown (with its measured size).
    if (candidate.size < options.minimumSize - kSizeUncertainty)
    {
      ++result.tooSmall;
      result.dropped.emplace_back(mesh.V.row(apex).transpose(),
                                  "under the minimum size (" +
                                      std::to_string(candidate.size).substr(0, 4) + " mm, " +
                                      std::to_string(candidate.height).substr(0, 4) + " high)");
      continue;
    }
    double likelihood = 0.0;
    for (int v : region)
    {
      likelihood += result.likelihood[v];
    }
    likelihood /= static_cast<double>(region.size());
    // Score: how cap-like its seed region is, how high it stands for its size (a hemisphere
    // stands half its size high), how round its base is.
    candidate.score = 0.5 * likelihood +
                      0.25 * std::min(1.0, candidate.height / (0.35 * candidate.size)) +
                      0.25 / candidate.elongation;
    candidates.push_back(std::move(candidate));
  }
  // One polyp seeded twice (a dome with a bent top) is one candidate: the better one.
  std::sort(candidates.begin(), candidates.end(),
            [](const PolypCandidate& a, const PolypCandidate& b)
            { return a.score != b.score ? a.score > b.score : a.size > b.size; });
  for (const PolypCandidate& candidate : candidates)
  {
    const bool duplicate = std::any_of(
        result.candidates.begin(), result.candidates.end(),
        [&](const PolypCandidate& kept)
        { return (kept.top - candidate.top).norm() < 0.5 * std::max(kept.size, candidate.size); });
    if (!duplicate)
    {
      result.candidates.push_back(candidate);
    }
  }
  stage("measuring candidates", 1.0);
  return result;
}

} // namespace tubular
