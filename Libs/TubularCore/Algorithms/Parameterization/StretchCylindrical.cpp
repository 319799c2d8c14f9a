#include "Parameterization/StretchCylindrical.h"

#include "Core/Errors.h"
#include "Mesh/MeshGeometry.h"
#include "Parameterization/ProgressiveMesh.h"

#include <Eigen/Geometry>
#include <boost/math/tools/minima.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <future>
#include <limits>
#include <numeric>

namespace tubular
{

namespace
{

constexpr double kSqrt2Over4 = 0.35355339059327376220;
constexpr double kInfinity = std::numeric_limits<double>::infinity();

double secondsSince(std::chrono::steady_clock::time_point start)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The surface triangle of a face, as the rows b_k of C * P^-1 with C = [-1 -1; 1 0; 0 1]: the
// Jacobian of the parameterization on the face is J = sum_k q_k b_k (q_k the parameter
// coordinates of corner k as a column, b_k a row).
struct FaceFrame
{
  double area = 0.0;
  double b[3][2] = {{0.0, 0.0}, {0.0, 0.0}, {0.0, 0.0}};
};

FaceFrame faceFrame(const Vertices& V, int i0, int i1, int i2)
{
  const Eigen::Vector3d x0 = V.row(i0);
  const Eigen::Vector3d d1 = V.row(i1).transpose() - x0;
  const Eigen::Vector3d d2 = V.row(i2).transpose() - x0;
  FaceFrame frame;
  const double l1 = d1.norm();
  const Eigen::Vector3d normal = d1.cross(d2);
  const double twiceArea = normal.norm();
  if (l1 <= 0.0 || twiceArea <= 0.0)
  {
    return frame;
  }
  frame.area = 0.5 * twiceArea;
  // P = [l1, x2; 0, y2] in an orthonormal frame of the face; M = P^-1.
  const double x2 = d2.dot(d1) / l1;
  const double y2 = twiceArea / l1;
  const double m00 = 1.0 / l1, m01 = -x2 / (l1 * y2), m11 = 1.0 / y2;
  frame.b[1][0] = m00;
  frame.b[1][1] = m01;
  frame.b[2][0] = 0.0;
  frame.b[2][1] = m11;
  frame.b[0][0] = -m00;
  frame.b[0][1] = -(m01 + m11);
  return frame;
}

// Symmetric stretch of one face times its area: A sqrt(2)/4 (F/s + F s / D), F = |J|, D = det J.
inline double faceStretch(double area, const double J[2][2], double s)
{
  const double D = J[0][0] * J[1][1] - J[0][1] * J[1][0];
  if (!(D > 0.0))
  {
    return kInfinity;
  }
  const double F =
      std::sqrt(J[0][0] * J[0][0] + J[0][1] * J[0][1] + J[1][0] * J[1][0] + J[1][1] * J[1][1]);
  return area * kSqrt2Over4 * (F / s + F * s / D);
}

// A face seen from one of its corners, with the other two corners' coordinates fixed.
struct LocalFace
{
  double area;
  double rest[2][2]; // sum of q_j b_j over the two fixed corners
  double b[2];       // b_k of the moving corner
};

// The sum of term(0) .. term(count - 1), the two halves on two cores when it is long enough to
// pay for a thread; the halves are always the same, so the sum does not depend on timing.
template <typename Term>
double sumInTwoHalves(size_t count, const Term& term)
{
  const auto range = [&term](size_t begin, size_t end)
  {
    double total = 0.0;
    for (size_t i = begin; i < end; ++i)
    {
      total += term(i);
    }
    return total;
  };
  constexpr size_t kParallelFrom = 50000;
  if (count < kParallelFrom)
  {
    return range(0, count);
  }
  auto first = std::async(std::launch::async, range, size_t(0), count / 2);
  const double second = range(count / 2, count);
  return first.get() + second;
}

class Embedding
{
public:
  Embedding(const TriangleMesh& mesh, const TubeEnds& ends, const ProgressiveMesh& hierarchy,
            const StretchOptions& options, StretchStatistics& statistics)
      : mesh_(mesh), hierarchy_(hierarchy), options_(options), statistics_(statistics)
  {
    const int n = mesh.vertexCount();
    boundary_.assign(n, -1);
    for (int v : ends.first)
    {
      boundary_[v] = 0;
    }
    for (int v : ends.second)
    {
      boundary_[v] = 1;
    }
    F_ = hierarchy.baseFaces;
    O_ = Faces::Zero(mesh.faceCount(), 3);
    faceAlive_ = hierarchy.baseFaceAlive;
    frames_.resize(mesh.faceCount());
    vertexFaces_.resize(n);
    lastImprovement_.assign(n, kInfinity);
    U_ = ParameterCoordinates::Zero(n, 2);
    for (int f = 0; f < mesh.faceCount(); ++f)
    {
      if (faceAlive_[f])
      {
        attachFace(f);
      }
    }
    alive_ = hierarchy.baseVertices;
    // Length estimate: area / circumference^2 * 2 pi is exact for a circular cylinder.
    const double circumference =
        0.5 * (loopLength(mesh, ends.first) + loopLength(mesh, ends.second));
    h_ = kTwoPi * surfaceArea(mesh) / (circumference * circumference);
    embedBase(ends);
  }

  CylindricalMap run()
  {
    const ProgressRange progress(options_.progress, 0.0, 1.0);
    optimizeLevel();
    size_t lastSweepCount = alive_.size();
    const size_t total = hierarchy_.splits.size();
    size_t next = 0;
    for (size_t i = 0; i < total; ++i)
    {
      applySplit(hierarchy_.splits[i]);
      if (alive_.size() >= options_.growthFactor * lastSweepCount)
      {
        optimizeLevel();
        lastSweepCount = alive_.size();
      }
      if (i >= next)
      {
        progress.report(static_cast<double>(i) / total,
                        "embedding level of " + std::to_string(alive_.size()) + " vertices");
        next = i + std::max<size_t>(1, total / 100);
      }
    }
    if (lastSweepCount != alive_.size())
    {
      optimizeLevel();
    }
    if (options_.globalIterations > 0)
    {
      polishGlobally(options_.globalIterations);
      optimizeLength();
    }
    CylindricalMap map;
    map.method = "stretch";
    map.length = h_;
    map.uv = U_;
    for (int v = 0; v < mesh_.vertexCount(); ++v)
    {
      map.uv(v, 0) = wrapAngle(U_(v, 0));
    }
    return map;
  }

private:
  // --- bookkeeping ---------------------------------------------------------------------------

  void attachFace(int f)
  {
    aliveFaces_.push_back(f);
    frames_[f] = faceFrame(mesh_.V, F_(f, 0), F_(f, 1), F_(f, 2));
    surfaceArea_ += frames_[f].area;
    for (int k = 0; k < 3; ++k)
    {
      vertexFaces_[F_(f, k)].push_back(f);
    }
  }

  void applySplit(const VertexSplit& split)
  {
    const int v = split.vertex, p = split.parent;
    for (int i = split.movedBegin; i < split.movedEnd; ++i)
    {
      const int f = hierarchy_.movedFaces[i];
      surfaceArea_ -= frames_[f].area;
      for (int k = 0; k < 3; ++k)
      {
        if (F_(f, k) == p)
        {
          F_(f, k) = v;
        }
      }
      frames_[f] = faceFrame(mesh_.V, F_(f, 0), F_(f, 1), F_(f, 2));
      surfaceArea_ += frames_[f].area;
      auto& parentFaces = vertexFaces_[p];
      parentFaces.erase(std::find(parentFaces.begin(), parentFaces.end(), f));
      vertexFaces_[v].push_back(f);
    }
    for (int f : split.revivedFaces)
    {
      if (f >= 0)
      {
        faceAlive_[f] = 1;
        attachFace(f);
      }
    }
    U_(v, 0) = U_(p, 0);
    U_(v, 1) = U_(p, 1);
    for (int f : split.revivedFaces)
    {
      if (f >= 0)
      {
        setRevivedOffsets(f, v, p);
      }
    }
    alive_.push_back(v);
    place(v, p);
    lastImprovement_[v] = kInfinity;
    optimizeVertex(v);
  }

  double scale() const { return std::sqrt(kTwoPi * h_ / surfaceArea_); }

  // Angle of corner k of face f on the face's branch.
  double cornerAngle(int f, int k) const { return U_(F_(f, k), 0) + kTwoPi * O_(f, k); }

  // Angle of corner k of face f, in the frame of corner `from` (whose own angle is U(F(f, from))).
  double cornerAngleFrom(int f, int k, int from) const
  {
    return U_(F_(f, k), 0) + kTwoPi * (O_(f, k) - O_(f, from));
  }

  static int cornerOf(const Faces& F, int f, int v)
  {
    return F(f, 0) == v ? 0 : (F(f, 1) == v ? 1 : 2);
  }

  // Offsets of a revived face (v, p, w in some order): v and p are on the same branch (v starts
  // next to p); w takes its branch relative to p from another face with the edge p-w.
  void setRevivedOffsets(int f, int v, int p)
  {
    const int kv = cornerOf(F_, f, v), kp = cornerOf(F_, f, p), kw = 3 - kv - kp;
    const int w = F_(f, kw);
    O_(f, kv) = 0;
    O_(f, kp) = 0;
    for (int g : vertexFaces_[p])
    {
      if (g != f && (F_(g, 0) == w || F_(g, 1) == w || F_(g, 2) == w))
      {
        O_(f, kw) = O_(g, cornerOf(F_, g, w)) - O_(g, cornerOf(F_, g, p));
        return;
      }
    }
    for (int g : vertexFaces_[v])
    {
      if (g != f && (F_(g, 0) == w || F_(g, 1) == w || F_(g, 2) == w))
      {
        O_(f, kw) = O_(g, cornerOf(F_, g, w)) - O_(g, cornerOf(F_, g, v));
        return;
      }
    }
    throw SolverError("the progressive mesh revives a face with no neighbour on edge " +
                      std::to_string(p) + "-" + std::to_string(w));
  }

  // --- base embedding ------------------------------------------------------------------------

  void embedBase(const TubeEnds& ends)
  {
    std::vector<int> first, second;
    std::vector<char> isBase(mesh_.vertexCount(), 0);
    for (int v : alive_)
    {
      isBase[v] = 1;
    }
    for (int v : ends.first)
    {
      if (isBase[v])
      {
        first.push_back(v);
      }
    }
    for (int v : ends.second)
    {
      if (isBase[v])
      {
        second.push_back(v);
      }
    }
    statistics_.baseVerticesFirstEnd = static_cast<int>(first.size());
    statistics_.baseVerticesSecondEnd = static_cast<int>(second.size());
    if (first.size() != 3 || second.size() != 3 || alive_.size() != 6)
    {
      throw SolverError("the base mesh has " + std::to_string(first.size()) + " and " +
                        std::to_string(second.size()) + " vertices on its ends and " +
                        std::to_string(alive_.size()) + " in all; expected 3, 3 and 6");
    }
    for (int j = 0; j < 3; ++j)
    {
      U_(first[j], 0) = kTwoPi * j / 3.0;
      U_(first[j], 1) = 0.0;
      U_(second[j], 1) = h_;
    }
    // Turn the second end until every base face is positive; keep the roundest choice.
    double bestQuality = -kInfinity, bestTurn = 0.0;
    for (int step = 0; step < 72; ++step)
    {
      const double turn = kTwoPi * step / 72.0;
      for (int j = 0; j < 3; ++j)
      {
        U_(second[j], 0) = turn + kTwoPi * j / 3.0;
      }
      setNearestOffsets();
      double quality = kInfinity;
      for (int f = 0; f < mesh_.faceCount(); ++f)
      {
        if (faceAlive_[f])
        {
          quality = std::min(quality, signedAreaQuality(f));
        }
      }
      if (quality > bestQuality)
      {
        bestQuality = quality;
        bestTurn = turn;
      }
    }
    if (!(bestQuality > 0.0))
    {
      throw SolverError("no valid embedding of the base mesh was found");
    }
    for (int j = 0; j < 3; ++j)
    {
      U_(second[j], 0) = bestTurn + kTwoPi * j / 3.0;
    }
    setNearestOffsets();
    // The six faces must tile the cylinder once.
    double total = 0.0;
    for (int f = 0; f < mesh_.faceCount(); ++f)
    {
      if (faceAlive_[f])
      {
        total += signedArea(f);
      }
    }
    if (std::abs(total - kTwoPi * h_) > 1e-6 * kTwoPi * h_)
    {
      throw SolverError("the base mesh does not wrap once around the cylinder");
    }
  }

  // Offsets that put each corner on the branch nearest corner 0 (for the base mesh).
  void setNearestOffsets()
  {
    for (int f = 0; f < mesh_.faceCount(); ++f)
    {
      if (!faceAlive_[f])
      {
        continue;
      }
      const double reference = U_(F_(f, 0), 0);
      O_(f, 0) = 0;
      for (int k = 1; k < 3; ++k)
      {
        O_(f, k) = static_cast<int>(std::lround((reference - U_(F_(f, k), 0)) / kTwoPi));
      }
    }
  }

  double signedArea(int f) const
  {
    const double ax = cornerAngle(f, 1) - cornerAngle(f, 0), ay = U_(F_(f, 1), 1) - U_(F_(f, 0), 1);
    const double bx = cornerAngle(f, 2) - cornerAngle(f, 0), by = U_(F_(f, 2), 1) - U_(F_(f, 0), 1);
    return 0.5 * (ax * by - ay * bx);
  }

  // Signed parameter area of face f over its squared longest parameter edge.
  double signedAreaQuality(int f) const
  {
    double q[3][2];
    for (int k = 0; k < 3; ++k)
    {
      q[k][0] = cornerAngle(f, k);
      q[k][1] = U_(F_(f, k), 1);
    }
    const double ax = q[1][0] - q[0][0], ay = q[1][1] - q[0][1];
    const double bx = q[2][0] - q[0][0], by = q[2][1] - q[0][1];
    const double longest = std::max(
        {ax * ax + ay * ay, bx * bx + by * by, (bx - ax) * (bx - ax) + (by - ay) * (by - ay)});
    return (ax * by - ay * bx) / longest;
  }

  // --- placing a split vertex ----------------------------------------------------------------

  // Places v at the centre of the kernel of its one-ring; when the kernel is empty, next to its
  // parent p on the side of its own faces, where the faces of v are slivers of valid ones.
  void place(int v, int p)
  {
    const double reference = U_(p, 0);
    U_(v, 1) = boundary_[v] == 1 ? h_ : 0.0;
    // Half-planes cross(b - a, x - a) > 0 for each face (v, a, b).
    struct HalfPlane
    {
      double ax, ay, dx, dy;
    };
    std::vector<HalfPlane> planes;
    for (int f : vertexFaces_[v])
    {
      int k = 0;
      while (F_(f, k) != v)
      {
        ++k;
      }
      const int a = F_(f, (k + 1) % 3), b = F_(f, (k + 2) % 3);
      const double ax = cornerAngleFrom(f, (k + 1) % 3, k) - U_(v, 0) + reference, ay = U_(a, 1);
      const double bx = cornerAngleFrom(f, (k + 2) % 3, k) - U_(v, 0) + reference, by = U_(b, 1);
      planes.push_back({ax, ay, bx - ax, by - ay});
    }
    bool placed = false;
    if (boundary_[v] >= 0)
    {
      // On the boundary line y = const: an interval of angles.
      const double y = U_(v, 1);
      double low = reference - M_PI, high = reference + M_PI;
      for (const HalfPlane& h : planes)
      {
        // dx (y - ay) - dy (x - ax) > 0
        const double k = -h.dy, c = h.dx * (y - h.ay) + h.dy * h.ax;
        if (k > 0.0)
        {
          low = std::max(low, -c / k);
        }
        else if (k < 0.0)
        {
          high = std::min(high, -c / k);
        }
        else if (c <= 0.0)
        {
          low = high;
        }
      }
      if (high - low > 1e-12 * std::max(1.0, h_))
      {
        U_(v, 0) = 0.5 * (low + high);
        placed = true;
      }
    }
    else
    {
      std::vector<Eigen::Vector2d> polygon = {{reference - M_PI, 0.0},
                                              {reference + M_PI, 0.0},
                                              {reference + M_PI, h_},
                                              {reference - M_PI, h_}};
      for (const HalfPlane& h : planes)
      {
        polygon = clip(polygon, h.ax, h.ay, h.dx, h.dy);
        if (polygon.size() < 3)
        {
          break;
        }
      }
      double area = 0.0;
      Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
      for (size_t i = 0; polygon.size() >= 3 && i < polygon.size(); ++i)
      {
        const Eigen::Vector2d& a = polygon[i];
        const Eigen::Vector2d& b = polygon[(i + 1) % polygon.size()];
        const double cross = a.x() * b.y() - a.y() * b.x();
        area += cross;
        centroid += cross * (a + b);
      }
      if (area > 1e-18 * h_ * h_)
      {
        centroid /= 3.0 * area;
        U_(v, 0) = centroid.x();
        U_(v, 1) = centroid.y();
        placed = true;
      }
    }
    if (!placed || !facesValid(v))
    {
      ++statistics_.emptyKernels;
      placeBesideParent(v, p, reference);
    }
  }

  static std::vector<Eigen::Vector2d> clip(const std::vector<Eigen::Vector2d>& polygon, double ax,
                                           double ay, double dx, double dy)
  {
    std::vector<Eigen::Vector2d> out;
    const auto side = [&](const Eigen::Vector2d& x)
    { return dx * (x.y() - ay) - dy * (x.x() - ax); };
    for (size_t i = 0; i < polygon.size(); ++i)
    {
      const Eigen::Vector2d& a = polygon[i];
      const Eigen::Vector2d& b = polygon[(i + 1) % polygon.size()];
      const double sa = side(a), sb = side(b);
      if (sa > 0.0)
      {
        out.push_back(a);
      }
      if ((sa > 0.0) != (sb > 0.0))
      {
        out.push_back(a + (b - a) * (sa / (sa - sb)));
      }
    }
    return out;
  }

  // The vertex split in the limit: v a small step from p. With v at p the faces v took over
  // from p are valid and the revived faces (those with both v and p) are flat; each revived
  // face (v, p, w) or (v, w, p) turns positive on one side of the line through p and w, so the
  // step goes into the wedge between those half-planes.
  void placeBesideParent(int v, int p, double reference)
  {
    const Eigen::Vector2d origin(reference, U_(p, 1));
    Eigen::Vector2d direction = Eigen::Vector2d::Zero();
    double nearest = kInfinity;
    for (int f : vertexFaces_[v])
    {
      int k = 0;
      while (F_(f, k) != v)
      {
        ++k;
      }
      const int next = F_(f, (k + 1) % 3), last = F_(f, (k + 2) % 3);
      for (int j : {(k + 1) % 3, (k + 2) % 3})
      {
        if (F_(f, j) != p)
        {
          const Eigen::Vector2d e(cornerAngleFrom(f, j, k) - U_(v, 0) + reference - origin.x(),
                                  U_(F_(f, j), 1) - origin.y());
          nearest = std::min(nearest, e.norm());
        }
      }
      if (next != p && last != p)
      {
        continue;
      }
      const int kw = next == p ? (k + 2) % 3 : (k + 1) % 3;
      const int w = F_(f, kw);
      const Eigen::Vector2d e(cornerAngleFrom(f, kw, k) - U_(v, 0) + reference - origin.x(),
                              U_(w, 1) - origin.y());
      // (v, p, w): area ~ cross(e, d) > 0; (v, w, p): area ~ -cross(e, d) > 0.
      Eigen::Vector2d normal(-e.y(), e.x());
      if (next == w)
      {
        normal = -normal;
      }
      if (normal.norm() > 0.0)
      {
        direction += normal.normalized();
      }
    }
    if (boundary_[v] >= 0)
    {
      direction.y() = 0.0;
    }
    if (direction.norm() == 0.0 || !std::isfinite(nearest))
    {
      throw SolverError("cannot place vertex " + std::to_string(v) + " of the progressive mesh");
    }
    direction.normalize();
    for (double step = 0.25 * nearest; step > 1e-14 * nearest; step *= 0.25)
    {
      U_(v, 0) = origin.x() + step * direction.x();
      U_(v, 1) = origin.y() + step * direction.y();
      if (facesValid(v))
      {
        return;
      }
    }
    throw SolverError("cannot place vertex " + std::to_string(v) +
                      " of the progressive mesh without folding a triangle");
  }

  bool facesValid(int v) const
  {
    for (int f : vertexFaces_[v])
    {
      if (!(signedAreaQuality(f) > 0.0))
      {
        return false;
      }
    }
    return true;
  }

  // --- optimization --------------------------------------------------------------------------

  // Moves v to lower the stretch of its faces, never leaving the kernel (the stretch grows
  // without bound as a face degenerates). Returns the decrease of sum A_t xi_t.
  double optimizeVertex(int v)
  {
    const double s = scale();
    const double c1 = kSqrt2Over4 / s, c2 = kSqrt2Over4 * s;
    faces_.clear();
    for (int f : vertexFaces_[v])
    {
      const FaceFrame& frame = frames_[f];
      LocalFace local{};
      local.area = frame.area;
      const int kv = cornerOf(F_, f, v);
      for (int k = 0; k < 3; ++k)
      {
        const int w = F_(f, k);
        if (w == v)
        {
          local.b[0] = frame.b[k][0];
          local.b[1] = frame.b[k][1];
          continue;
        }
        const double q0 = cornerAngleFrom(f, k, kv), q1 = U_(w, 1);
        for (int c = 0; c < 2; ++c)
        {
          local.rest[0][c] += q0 * frame.b[k][c];
          local.rest[1][c] += q1 * frame.b[k][c];
        }
      }
      faces_.push_back(local);
    }
    const bool onBoundary = boundary_[v] >= 0;

    // Value, gradient and Hessian of sum_t A_t xi_t at x.
    const auto evaluate = [&](const double x[2], double* gradient, double hessian[2][2])
    {
      double value = 0.0;
      if (gradient)
      {
        gradient[0] = gradient[1] = 0.0;
        hessian[0][0] = hessian[0][1] = hessian[1][0] = hessian[1][1] = 0.0;
      }
      for (const LocalFace& t : faces_)
      {
        double J[2][2];
        for (int r = 0; r < 2; ++r)
        {
          for (int c = 0; c < 2; ++c)
          {
            J[r][c] = t.rest[r][c] + x[r] * t.b[c];
          }
        }
        const double D = J[0][0] * J[1][1] - J[0][1] * J[1][0];
        if (!(D > 0.0))
        {
          return kInfinity;
        }
        const double F2 =
            J[0][0] * J[0][0] + J[0][1] * J[0][1] + J[1][0] * J[1][0] + J[1][1] * J[1][1];
        const double F = std::sqrt(F2);
        value += t.area * (c1 * F + c2 * F / D);
        if (!gradient)
        {
          continue;
        }
        const double bb = t.b[0] * t.b[0] + t.b[1] * t.b[1];
        // grad F = J b^T / F; grad D = (b0 J11 - b1 J10, b1 J00 - b0 J01).
        const double gF[2] = {(J[0][0] * t.b[0] + J[0][1] * t.b[1]) / F,
                              (J[1][0] * t.b[0] + J[1][1] * t.b[1]) / F};
        const double gD[2] = {t.b[0] * J[1][1] - t.b[1] * J[1][0],
                              t.b[1] * J[0][0] - t.b[0] * J[0][1]};
        const double invD = 1.0 / D;
        const double a = t.area;
        for (int i = 0; i < 2; ++i)
        {
          gradient[i] += a * (c1 * gF[i] + c2 * (gF[i] * invD - F * gD[i] * invD * invD));
          for (int j = 0; j < 2; ++j)
          {
            const double hF = ((i == j ? bb : 0.0) - gF[i] * gF[j]) / F;
            const double hFD = hF * invD - (gF[i] * gD[j] + gD[i] * gF[j]) * invD * invD +
                               2.0 * F * gD[i] * gD[j] * invD * invD * invD;
            hessian[i][j] += a * (c1 * hF + c2 * hFD);
          }
        }
      }
      return value;
    };

    double x[2] = {U_(v, 0), U_(v, 1)};
    double gradient[2], hessian[2][2];
    double value = evaluate(x, gradient, hessian);
    const double initial = value;
    if (!std::isfinite(value))
    {
      return 0.0;
    }
    for (int iteration = 0; iteration < 12; ++iteration)
    {
      double step[2];
      if (onBoundary)
      {
        step[0] = hessian[0][0] > 0.0 ? -gradient[0] / hessian[0][0] : -gradient[0];
        step[1] = 0.0;
      }
      else
      {
        const double det = hessian[0][0] * hessian[1][1] - hessian[0][1] * hessian[1][0];
        if (hessian[0][0] > 0.0 && det > 0.0)
        {
          step[0] = -(hessian[1][1] * gradient[0] - hessian[0][1] * gradient[1]) / det;
          step[1] = -(hessian[0][0] * gradient[1] - hessian[1][0] * gradient[0]) / det;
        }
        else
        {
          step[0] = -gradient[0];
          step[1] = -gradient[1];
        }
      }
      const double slope = gradient[0] * step[0] + gradient[1] * step[1];
      if (!(slope < 0.0))
      {
        break;
      }
      double t = 1.0;
      double trial[2];
      double trialValue = kInfinity;
      for (int halving = 0; halving < 30; ++halving)
      {
        trial[0] = x[0] + t * step[0];
        trial[1] = x[1] + t * step[1];
        trialValue = evaluate(trial, nullptr, nullptr);
        if (trialValue <= value + 1e-4 * t * slope)
        {
          break;
        }
        t *= 0.5;
      }
      if (!(trialValue < value))
      {
        break;
      }
      x[0] = trial[0];
      x[1] = trial[1];
      const double previous = value;
      value = evaluate(x, gradient, hessian);
      if (previous - value <= 1e-12 * previous)
      {
        break;
      }
    }
    U_(v, 0) = x[0];
    U_(v, 1) = x[1];
    const double improvement = initial - value;
    lastImprovement_[v] = improvement;
    return improvement;
  }

  // Sum of A_t xi_t over the alive faces at the coordinates x (the angles of the alive
  // vertices in the order of alive_, then their axial coordinates; `slot` maps a vertex to its
  // position), and its gradient. Infinite when a face is flat or reversed.
  double energyAndGradient(const Eigen::VectorXd& x, const std::vector<int>& slot,
                           Eigen::VectorXd* gradient) const
  {
    const int m = static_cast<int>(alive_.size());
    const double s = scale();
    const double c1 = kSqrt2Over4 / s, c2 = kSqrt2Over4 * s;
    if (gradient)
    {
      gradient->setZero(2 * m);
    }
    double total = 0.0;
    for (int f : aliveFaces_)
    {
      const FaceFrame& frame = frames_[f];
      int index[3];
      double J[2][2] = {{0.0, 0.0}, {0.0, 0.0}};
      for (int k = 0; k < 3; ++k)
      {
        index[k] = slot[F_(f, k)];
        const double q0 = x[index[k]] + kTwoPi * O_(f, k), q1 = x[m + index[k]];
        for (int c = 0; c < 2; ++c)
        {
          J[0][c] += q0 * frame.b[k][c];
          J[1][c] += q1 * frame.b[k][c];
        }
      }
      const double D = J[0][0] * J[1][1] - J[0][1] * J[1][0];
      if (!(D > 0.0))
      {
        return kInfinity;
      }
      const double F =
          std::sqrt(J[0][0] * J[0][0] + J[0][1] * J[0][1] + J[1][0] * J[1][0] + J[1][1] * J[1][1]);
      total += frame.area * (c1 * F + c2 * F / D);
      if (!gradient)
      {
        continue;
      }
      const double invD = 1.0 / D;
      for (int k = 0; k < 3; ++k)
      {
        const double b0 = frame.b[k][0], b1 = frame.b[k][1];
        const double gF[2] = {(J[0][0] * b0 + J[0][1] * b1) / F, (J[1][0] * b0 + J[1][1] * b1) / F};
        const double gD[2] = {b0 * J[1][1] - b1 * J[1][0], b1 * J[0][0] - b0 * J[0][1]};
        for (int i = 0; i < 2; ++i)
        {
          (*gradient)[i * m + index[k]] +=
              frame.area * (c1 * gF[i] + c2 * (gF[i] * invD - F * gD[i] * invD * invD));
        }
      }
    }
    if (gradient)
    {
      for (int i = 0; i < m; ++i)
      {
        if (boundary_[alive_[i]] >= 0)
        {
          (*gradient)[m + i] = 0.0; // the ends stay on their circles
        }
      }
    }
    return total;
  }

  // Limited-memory BFGS over all alive vertices at once, with a backtracking line search that
  // never accepts a reversed face (the energy is infinite there). It moves what vertex-by-vertex
  // sweeps move only slowly: whole regions that must grow or shrink together.
  void polishGlobally(int iterations)
  {
    const auto start = std::chrono::steady_clock::now();
    const int m = static_cast<int>(alive_.size());
    std::vector<int> slot(mesh_.vertexCount(), -1);
    Eigen::VectorXd x(2 * m);
    for (int i = 0; i < m; ++i)
    {
      slot[alive_[i]] = i;
      x[i] = U_(alive_[i], 0);
      x[m + i] = U_(alive_[i], 1);
    }
    Eigen::VectorXd g(2 * m), gNew(2 * m);
    double energy = energyAndGradient(x, slot, &g);
    const int memory = 8;
    std::vector<Eigen::VectorXd> steps, changes;
    std::vector<double> rhos;
    for (int iteration = 0; iteration < iterations && std::isfinite(energy); ++iteration)
    {
      // Two-loop recursion.
      Eigen::VectorXd direction = -g;
      std::vector<double> alphas(steps.size());
      for (int i = static_cast<int>(steps.size()) - 1; i >= 0; --i)
      {
        alphas[i] = rhos[i] * steps[i].dot(direction);
        direction -= alphas[i] * changes[i];
      }
      if (!steps.empty())
      {
        direction *= steps.back().dot(changes.back()) / changes.back().squaredNorm();
      }
      else
      {
        direction *= 1e-3 / std::max(1e-300, g.cwiseAbs().maxCoeff());
      }
      for (size_t i = 0; i < steps.size(); ++i)
      {
        const double beta = rhos[i] * changes[i].dot(direction);
        direction += (alphas[i] - beta) * steps[i];
      }
      double slope = g.dot(direction);
      if (!(slope < 0.0))
      {
        direction = -g * (1e-3 / std::max(1e-300, g.cwiseAbs().maxCoeff()));
        slope = g.dot(direction);
        steps.clear();
        changes.clear();
        rhos.clear();
      }
      double t = 1.0, trialEnergy = kInfinity;
      Eigen::VectorXd trial;
      for (int halving = 0; halving < 40; ++halving)
      {
        trial = x + t * direction;
        trialEnergy = energyAndGradient(trial, slot, nullptr);
        if (trialEnergy <= energy + 1e-4 * t * slope)
        {
          break;
        }
        t *= 0.5;
      }
      if (!(trialEnergy < energy))
      {
        break;
      }
      energyAndGradient(trial, slot, &gNew);
      const Eigen::VectorXd step = trial - x, change = gNew - g;
      const double curvature = step.dot(change);
      if (curvature > 1e-16 * step.norm() * change.norm())
      {
        steps.push_back(step);
        changes.push_back(change);
        rhos.push_back(1.0 / curvature);
        if (static_cast<int>(steps.size()) > memory)
        {
          steps.erase(steps.begin());
          changes.erase(changes.begin());
          rhos.erase(rhos.begin());
        }
      }
      const double previous = energy;
      x = trial;
      g = gNew;
      energy = trialEnergy;
      if (previous - energy < 1e-9 * previous)
      {
        break;
      }
    }
    for (int i = 0; i < m; ++i)
    {
      U_(alive_[i], 0) = x[i];
      U_(alive_[i], 1) = x[m + i];
    }
    statistics_.embeddingSeconds += secondsSince(start);
  }

  double totalStretch() const
  {
    const double s = scale();
    return sumInTwoHalves(aliveFaces_.size(),
                          [&](size_t i)
                          {
                            const int f = aliveFaces_[i];
                            double J[2][2];
                            jacobian(f, J);
                            return faceStretch(frames_[f].area, J, s);
                          });
  }

  void jacobian(int f, double J[2][2]) const
  {
    const FaceFrame& frame = frames_[f];
    J[0][0] = J[0][1] = J[1][0] = J[1][1] = 0.0;
    for (int k = 0; k < 3; ++k)
    {
      const double q0 = cornerAngle(f, k), q1 = U_(F_(f, k), 1);
      for (int c = 0; c < 2; ++c)
      {
        J[0][c] += q0 * frame.b[k][c];
        J[1][c] += q1 * frame.b[k][c];
      }
    }
  }

  // Full sweeps over the level, each followed by the length optimization, until the relative
  // improvement drops below the tolerance.
  void optimizeLevel()
  {
    for (int sweep = 0; sweep < options_.maximumSweepsPerLevel; ++sweep)
    {
      const auto start = std::chrono::steady_clock::now();
      const double before = totalStretch();
      std::vector<int> order = alive_;
      std::stable_sort(order.begin(), order.end(),
                       [&](int a, int b) { return lastImprovement_[a] > lastImprovement_[b]; });
      for (int v : order)
      {
        optimizeVertex(v);
      }
      ++statistics_.sweeps;
      statistics_.embeddingSeconds += secondsSince(start);
      optimizeLength();
      const double after = totalStretch();
      if (!(before - after > options_.tolerance * before))
      {
        break;
      }
    }
    if (static_cast<int>(alive_.size()) <= options_.globalLevelVertices &&
        options_.globalLevelIterations > 0)
    {
      polishGlobally(options_.globalLevelIterations);
      optimizeLength();
    }
  }

  // Brent's method on the stored Jacobians: scaling h by sigma multiplies the axial row of
  // every Jacobian by sigma (errata: diag(1, s) J for the Jacobian of u).
  void optimizeLength()
  {
    const auto start = std::chrono::steady_clock::now();
    std::vector<std::array<double, 5>> stored; // area, J00, J01, J10, J11
    stored.reserve(aliveFaces_.size());
    for (int f : aliveFaces_)
    {
      double J[2][2];
      jacobian(f, J);
      stored.push_back({frames_[f].area, J[0][0], J[0][1], J[1][0], J[1][1]});
    }
    const auto energy = [&](double sigma)
    {
      const double s = std::sqrt(kTwoPi * h_ * sigma / surfaceArea_);
      return sumInTwoHalves(stored.size(),
                            [&](size_t i)
                            {
                              const auto& t = stored[i];
                              const double J[2][2] = {{t[1], t[2]}, {sigma * t[3], sigma * t[4]}};
                              return faceStretch(t[0], J, s);
                            });
    };
    const auto best = boost::math::tools::brent_find_minima(energy, 0.25, 4.0, 40);
    if (best.second < energy(1.0))
    {
      h_ *= best.first;
      for (int v : alive_)
      {
        U_(v, 1) *= best.first;
      }
    }
    statistics_.lengthSeconds += secondsSince(start);
  }

  const TriangleMesh& mesh_;
  const ProgressiveMesh& hierarchy_;
  const StretchOptions& options_;
  StretchStatistics& statistics_;
  std::vector<int> boundary_;
  Faces F_;
  /// Branch of each face corner: inside face f the angle of corner k is U(F(f,k)) + 2 pi O(f,k).
  /// Angles are never wrapped while embedding, so a face keeps its offsets as vertices move.
  Faces O_;
  std::vector<char> faceAlive_;
  std::vector<FaceFrame> frames_;
  std::vector<std::vector<int>> vertexFaces_;
  std::vector<double> lastImprovement_;
  std::vector<int> alive_;
  std::vector<int> aliveFaces_;
  std::vector<LocalFace> faces_;
  ParameterCoordinates U_;
  double h_ = 1.0;
  double surfaceArea_ = 0.0;
};

} // namespace

CylindricalMap stretchCylindricalMap(const TriangleMesh& mesh, const TubeEnds& ends,
                                     const StretchOptions& options, StretchStatistics* statistics)
{
  StretchStatistics local;
  StretchStatistics& stats = statistics ? *statistics : local;
  stats = StretchStatistics{};
  const ProgressRange progress(options.progress, 0.0, 1.0);
  const auto start = std::chrono::steady_clock::now();
  const ProgressiveMesh hierarchy = buildProgressiveMesh(mesh, ends, progress.subrange(0.0, 0.25));
  stats.hierarchySeconds = secondsSince(start);
  stats.unorderedCollapses = hierarchy.unorderedCollapses;
  StretchOptions embeddingOptions = options;
  embeddingOptions.progress = progress.subrange(0.25, 1.0);
  Embedding embedding(mesh, ends, hierarchy, embeddingOptions, stats);
  CylindricalMap map = embedding.run();
  progress.report(1.0, "stretch map done");
  return map;
}

} // namespace tubular
