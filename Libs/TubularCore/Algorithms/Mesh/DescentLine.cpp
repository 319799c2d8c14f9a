#include "Mesh/DescentLine.h"

#include "Core/Errors.h"

#include <Eigen/Dense>

#include <cmath>
#include <limits>

namespace tubular
{

Eigen::Vector3d faceGradient(const TriangleMesh& mesh, const Eigen::VectorXd& field, int f)
{
  const Eigen::Vector3d x[3] = {mesh.V.row(mesh.F(f, 0)), mesh.V.row(mesh.F(f, 1)),
                                mesh.V.row(mesh.F(f, 2))};
  const Eigen::Vector3d normal = (x[1] - x[0]).cross(x[2] - x[0]);
  const double twiceArea2 = normal.squaredNorm();
  Eigen::Vector3d gradient = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k)
  {
    // grad of the hat function of corner k: n x (edge opposite k) / (2A), edge oriented CCW.
    const Eigen::Vector3d opposite = x[(k + 2) % 3] - x[(k + 1) % 3];
    gradient += field[mesh.F(f, k)] * normal.cross(opposite) / twiceArea2;
  }
  return gradient;
}

namespace
{

struct Tracer
{
  const TriangleMesh& mesh;
  const MeshConnectivity& c;
  const Eigen::VectorXd& field;
  const std::vector<char>& stop;
  const std::vector<char>& avoid;
  double snap;

  Eigen::Vector3d position(int v) const { return mesh.V.row(v).transpose(); }

  // Intersects the ray p + s d (s > 0) with segment a-b of face f's plane; returns t in [0,1]
  // along a-b, or -1.
  double intersect(const Eigen::Vector3d& p, const Eigen::Vector3d& d, int a, int b) const
  {
    const Eigen::Vector3d xa = position(a), xb = position(b);
    Eigen::Matrix<double, 3, 2> A;
    A.col(0) = d;
    A.col(1) = xa - xb;
    const Eigen::Vector2d st = A.colPivHouseholderQr().solve(xa - p);
    const double s = st[0], t = st[1];
    if (!(s > 1e-14) || t < -1e-9 || t > 1.0 + 1e-9)
    {
      return -1.0;
    }
    return std::min(1.0, std::max(0.0, t));
  }

  // A point at parameter t on the segment from a to b, as a SurfacePoint, snapping to an end.
  SurfacePoint pointOnSegment(int a, int b, double t) const
  {
    if (t < snap && !avoid[a])
    {
      return SurfacePoint::atVertex(a);
    }
    if (t > 1.0 - snap && !avoid[b])
    {
      return SurfacePoint::atVertex(b);
    }
    const int e = c.findEdge(a, b);
    t = std::min(1.0 - 1e-9, std::max(1e-9, t));
    return c.edges[e][0] == a ? SurfacePoint::onEdge(e, t) : SurfacePoint::onEdge(e, 1.0 - t);
  }

  Eigen::Vector3d location(const SurfacePoint& p) const
  {
    if (p.isVertex())
    {
      return position(p.vertex);
    }
    return (1.0 - p.t) * position(c.edges[p.edge][0]) + p.t * position(c.edges[p.edge][1]);
  }

  // Next point from vertex v.
  SurfacePoint stepFromVertex(int v) const
  {
    double steepest = 0.0;
    SurfacePoint best;
    bool found = false;
    for (int i = c.vertexFaceOffsets[v]; i < c.vertexFaceOffsets[v + 1]; ++i)
    {
      const int f = c.vertexFaces[i];
      const Eigen::Vector3d d = -faceGradient(mesh, field, f);
      const double slope = d.norm();
      if (slope <= steepest)
      {
        continue;
      }
      const int k = [&]
      {
        for (int j = 0; j < 3; ++j)
        {
          if (mesh.F(f, j) == v)
          {
            return j;
          }
        }
        return 0;
      }();
      const int a = mesh.F(f, (k + 1) % 3), b = mesh.F(f, (k + 2) % 3);
      const Eigen::Vector3d ea = position(a) - position(v), eb = position(b) - position(v);
      Eigen::Matrix2d G;
      G << ea.dot(ea), ea.dot(eb), ea.dot(eb), eb.dot(eb);
      const Eigen::Vector2d ab = G.ldlt().solve(Eigen::Vector2d(d.dot(ea), d.dot(eb)));
      if (ab[0] > 0.0 && ab[1] > 0.0)
      {
        steepest = slope;
        best = pointOnSegment(a, b, ab[1] / (ab[0] + ab[1]));
        found = true;
      }
    }
    if (found && !(best.isVertex() && best.vertex == v))
    {
      return best;
    }
    // No face contains the descent direction: follow the steepest descending edge.
    double bestSlope = 0.0;
    int next = -1;
    for (int k = c.vertexEdgeOffsets[v]; k < c.vertexEdgeOffsets[v + 1]; ++k)
    {
      const int w = c.otherVertex(c.vertexEdges[k], v);
      const double slope = (field[v] - field[w]) / (position(v) - position(w)).norm();
      if (slope > bestSlope)
      {
        bestSlope = slope;
        next = w;
      }
    }
    if (next < 0)
    {
      throw SolverError("the descent line is stuck at vertex " + std::to_string(v) +
                        " (a local minimum of the function)");
    }
    return SurfacePoint::atVertex(next);
  }

  // Next point from a point on edge e, having arrived from face `from`.
  SurfacePoint stepFromEdge(const SurfacePoint& p, int from) const
  {
    const int e = p.edge;
    const int a = c.edges[e][0], b = c.edges[e][1];
    const int f = c.otherFace(e, from);
    const Eigen::Vector3d x = location(p);
    if (f >= 0)
    {
      const Eigen::Vector3d d = -faceGradient(mesh, field, f);
      int o = -1;
      for (int k = 0; k < 3; ++k)
      {
        if (mesh.F(f, k) != a && mesh.F(f, k) != b)
        {
          o = mesh.F(f, k);
        }
      }
      const Eigen::Vector3d edge = position(b) - position(a);
      Eigen::Vector3d inward = position(o) - position(a);
      inward -= inward.dot(edge) / edge.squaredNorm() * edge;
      if (d.dot(inward) > 1e-12 * d.norm() * inward.norm())
      {
        const double ta = intersect(x, d, a, o);
        if (ta >= 0.0)
        {
          return pointOnSegment(a, o, ta);
        }
        const double tb = intersect(x, d, b, o);
        if (tb >= 0.0)
        {
          return pointOnSegment(b, o, tb);
        }
        return SurfacePoint::atVertex(o);
      }
    }
    // The gradients meet head-on at this edge (or it is a boundary): slide down along it.
    return SurfacePoint::atVertex(field[a] <= field[b] ? a : b);
  }

  // The face the segment from p to q lies in, used to know where the next step comes from.
  int faceOfSegment(const SurfacePoint& p, const SurfacePoint& q) const
  {
    const auto faces = [&](const SurfacePoint& s)
    {
      std::vector<int> list;
      if (s.isVertex())
      {
        list.assign(c.vertexFaces.begin() + c.vertexFaceOffsets[s.vertex],
                    c.vertexFaces.begin() + c.vertexFaceOffsets[s.vertex + 1]);
      }
      else
      {
        for (int side = 0; side < std::min(2, c.edgeFaceCount[s.edge]); ++side)
        {
          list.push_back(c.edgeFaces[s.edge][side]);
        }
      }
      return list;
    };
    const auto fp = faces(p), fq = faces(q);
    // Prefer a face that the segment crosses (containing both points but not both on its edge).
    int fallback = -1;
    for (int f : fp)
    {
      if (std::find(fq.begin(), fq.end(), f) != fq.end())
      {
        if (q.isVertex() || p.isVertex() || p.edge != q.edge)
        {
          return f;
        }
        fallback = f;
      }
    }
    return fallback;
  }
};

} // namespace

std::vector<SurfacePoint> traceDescentLine(const TriangleMesh& mesh, const MeshConnectivity& c,
                                           const Eigen::VectorXd& field, int start,
                                           const std::vector<char>& stop,
                                           const std::vector<char>& avoid, double snap)
{
  const Tracer tracer{mesh, c, field, stop, avoid, snap};
  std::vector<SurfacePoint> line = {SurfacePoint::atVertex(start)};
  const size_t limit = 4 * static_cast<size_t>(mesh.faceCount()) + 16;
  while (line.size() < limit)
  {
    const SurfacePoint& current = line.back();
    if (current.isVertex() && stop[current.vertex] && line.size() > 1)
    {
      return line;
    }
    if (!current.isVertex())
    {
      const int a = c.edges[current.edge][0], b = c.edges[current.edge][1];
      if (stop[a] && stop[b])
      {
        if (c.isBoundaryEdge(current.edge))
        {
          return line;
        }
        // An interior edge between two stop vertices: end at the nearer one.
        line.back() = SurfacePoint::atVertex(current.t < 0.5 ? a : b);
        return line;
      }
    }
    SurfacePoint next;
    if (current.isVertex())
    {
      next = tracer.stepFromVertex(current.vertex);
    }
    else
    {
      const int from = tracer.faceOfSegment(line[line.size() - 2], current);
      next = tracer.stepFromEdge(current, from);
    }
    line.push_back(next);
  }
  throw SolverError("the descent line did not reach its end within " + std::to_string(limit) +
                    " steps");
}

} // namespace tubular
