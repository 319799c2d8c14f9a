#include "Mesh/TriangleTree.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <limits>
#include <numeric>

namespace tubular
{

namespace
{

constexpr int kLeafSize = 4;

// Closest point of triangle (a, b, c) to p (Ericson, Real-Time Collision Detection 5.1.5).
Eigen::Vector3d closestOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                  const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                                  Eigen::Vector3d& barycentric)
{
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0)
  {
    barycentric << 1, 0, 0;
    return a;
  }
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3)
  {
    barycentric << 0, 1, 0;
    return b;
  }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0)
  {
    const double v = d1 / (d1 - d3);
    barycentric << 1 - v, v, 0;
    return a + v * ab;
  }
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6)
  {
    barycentric << 0, 0, 1;
    return c;
  }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0)
  {
    const double w = d2 / (d2 - d6);
    barycentric << 1 - w, 0, w;
    return a + w * ac;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
  {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    barycentric << 0, 1 - w, w;
    return b + w * (c - b);
  }
  const double denominator = 1.0 / (va + vb + vc);
  const double v = vb * denominator, w = vc * denominator;
  barycentric << 1 - v - w, v, w;
  return a + ab * v + ac * w;
}

double boxDistance2(const Eigen::Vector3d& p, const Eigen::Vector3d& low,
                    const Eigen::Vector3d& high)
{
  return (p.cwiseMax(low).cwiseMin(high) - p).squaredNorm();
}

bool segmentMeetsBox(const Eigen::Vector3d& p, const Eigen::Vector3d& d, const Eigen::Vector3d& low,
                     const Eigen::Vector3d& high)
{
  double t0 = 0.0, t1 = 1.0;
  for (int k = 0; k < 3; ++k)
  {
    if (std::abs(d[k]) < 1e-300)
    {
      if (p[k] < low[k] || p[k] > high[k])
      {
        return false;
      }
      continue;
    }
    double a = (low[k] - p[k]) / d[k], b = (high[k] - p[k]) / d[k];
    if (a > b)
    {
      std::swap(a, b);
    }
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1)
    {
      return false;
    }
  }
  return true;
}

} // namespace

bool segmentCrossesTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& q,
                            const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                            const Eigen::Vector3d& c, double* t)
{
  const Eigen::Vector3d d = q - p, e1 = b - a, e2 = c - a;
  const Eigen::Vector3d h = d.cross(e2);
  const double det = e1.dot(h);
  const double scale = e1.norm() * e2.norm() * d.norm();
  if (std::abs(det) <= 1e-14 * scale)
  {
    return false; // parallel
  }
  const double inverse = 1.0 / det;
  const Eigen::Vector3d s = p - a;
  const double u = inverse * s.dot(h);
  if (u < 0.0 || u > 1.0)
  {
    return false;
  }
  const Eigen::Vector3d r = s.cross(e1);
  const double v = inverse * d.dot(r);
  if (v < 0.0 || u + v > 1.0)
  {
    return false;
  }
  const double along = inverse * e2.dot(r);
  if (t)
  {
    *t = along;
  }
  return along > 1e-9 && along < 1.0 - 1e-9;
}

TriangleTree::TriangleTree(const Vertices& V, const Faces& F) : V_(V), F_(F)
{
  const int m = static_cast<int>(F.rows());
  order_.resize(m);
  std::iota(order_.begin(), order_.end(), 0);
  centroids_.resize(m);
  for (int f = 0; f < m; ++f)
  {
    centroids_[f] = (V.row(F(f, 0)) + V.row(F(f, 1)) + V.row(F(f, 2))).transpose() / 3.0;
  }
  nodes_.reserve(2 * m / kLeafSize + 2);
  if (m > 0)
  {
    build(0, m);
  }
}

int TriangleTree::build(int begin, int end)
{
  const int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  Eigen::Vector3d low = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d high = -low;
  Eigen::Vector3d cLow = low, cHigh = high;
  for (int i = begin; i < end; ++i)
  {
    const int f = order_[i];
    for (int k = 0; k < 3; ++k)
    {
      low = low.cwiseMin(V_.row(F_(f, k)).transpose());
      high = high.cwiseMax(V_.row(F_(f, k)).transpose());
    }
    cLow = cLow.cwiseMin(centroids_[f]);
    cHigh = cHigh.cwiseMax(centroids_[f]);
  }
  nodes_[index].low = low;
  nodes_[index].high = high;
  if (end - begin <= kLeafSize)
  {
    nodes_[index].begin = begin;
    nodes_[index].end = end;
    return index;
  }
  int axis = 0;
  (cHigh - cLow).maxCoeff(&axis);
  const int middle = (begin + end) / 2;
  std::nth_element(order_.begin() + begin, order_.begin() + middle, order_.begin() + end,
                   [&](int a, int b) { return centroids_[a][axis] < centroids_[b][axis]; });
  const int left = build(begin, middle);
  const int right = build(middle, end);
  nodes_[index].left = left;
  nodes_[index].right = right;
  return index;
}

bool TriangleTree::segmentHits(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const
{
  if (nodes_.empty())
  {
    return false;
  }
  const Eigen::Vector3d d = to - from;
  std::vector<int> stack = {0};
  while (!stack.empty())
  {
    const Node& node = nodes_[stack.back()];
    stack.pop_back();
    if (!segmentMeetsBox(from, d, node.low, node.high))
    {
      continue;
    }
    if (node.left < 0)
    {
      for (int i = node.begin; i < node.end; ++i)
      {
        const int f = order_[i];
        if (segmentCrossesTriangle(from, to, V_.row(F_(f, 0)), V_.row(F_(f, 1)), V_.row(F_(f, 2))))
        {
          return true;
        }
      }
      continue;
    }
    stack.push_back(node.left);
    stack.push_back(node.right);
  }
  return false;
}

TriangleTree::ClosestPoint TriangleTree::closestPoint(const Eigen::Vector3d& p) const
{
  ClosestPoint best;
  double bestDistance2 = std::numeric_limits<double>::infinity();
  if (nodes_.empty())
  {
    return best;
  }
  std::vector<int> stack = {0};
  while (!stack.empty())
  {
    const Node& node = nodes_[stack.back()];
    stack.pop_back();
    if (boxDistance2(p, node.low, node.high) >= bestDistance2)
    {
      continue;
    }
    if (node.left < 0)
    {
      for (int i = node.begin; i < node.end; ++i)
      {
        const int f = order_[i];
        Eigen::Vector3d barycentric;
        const Eigen::Vector3d q =
            closestOnTriangle(p, V_.row(F_(f, 0)), V_.row(F_(f, 1)), V_.row(F_(f, 2)), barycentric);
        const double d2 = (q - p).squaredNorm();
        if (d2 < bestDistance2)
        {
          bestDistance2 = d2;
          best.face = f;
          best.point = q;
          best.barycentric = barycentric;
        }
      }
      continue;
    }
    // Visit the nearer child first.
    const double dl = boxDistance2(p, nodes_[node.left].low, nodes_[node.left].high);
    const double dr = boxDistance2(p, nodes_[node.right].low, nodes_[node.right].high);
    if (dl < dr)
    {
      stack.push_back(node.right);
      stack.push_back(node.left);
    }
    else
    {
      stack.push_back(node.left);
      stack.push_back(node.right);
    }
  }
  best.distance = std::sqrt(bestDistance2);
  return best;
}

} // namespace tubular
