#include "Parameterization/ProgressiveMesh.h"

#include "Core/Errors.h"

#include <Eigen/Dense>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include <algorithm>
#include <limits>
#include <queue>

namespace tubular
{

namespace
{

struct MeshTraits : public OpenMesh::DefaultTraits
{
  typedef OpenMesh::Vec3d Point;
  VertexAttributes(OpenMesh::Attributes::Status);
  EdgeAttributes(OpenMesh::Attributes::Status);
  HalfedgeAttributes(OpenMesh::Attributes::Status | OpenMesh::Attributes::PrevHalfedge);
  FaceAttributes(OpenMesh::Attributes::Status);
};
using HalfedgeMesh = OpenMesh::TriMesh_ArrayKernelT<MeshTraits>;
using VertexHandle = HalfedgeMesh::VertexHandle;
using HalfedgeHandle = HalfedgeMesh::HalfedgeHandle;
using FaceHandle = HalfedgeMesh::FaceHandle;

Eigen::Vector3d toEigen(const OpenMesh::Vec3d& p)
{
  return {p[0], p[1], p[2]};
}

// Garland-Heckbert quadric as a symmetric 4x4 matrix.
using Quadric = Eigen::Matrix4d;

class Simplifier
{
public:
  Simplifier(const TriangleMesh& input, const TubeEnds& ends) : input_(input)
  {
    for (int v = 0; v < input.vertexCount(); ++v)
    {
      mesh_.add_vertex(OpenMesh::Vec3d(input.V(v, 0), input.V(v, 1), input.V(v, 2)));
    }
    for (int f = 0; f < input.faceCount(); ++f)
    {
      const FaceHandle face =
          mesh_.add_face(mesh_.vertex_handle(input.F(f, 0)), mesh_.vertex_handle(input.F(f, 1)),
                         mesh_.vertex_handle(input.F(f, 2)));
      if (!face.is_valid() || face.idx() != f)
      {
        throw TopologyError("the tube is not a manifold surface (face " + std::to_string(f) +
                            " cannot be added to a half-edge mesh)");
      }
    }
    loop_.assign(input.vertexCount(), -1);
    for (int v : ends.first)
    {
      loop_[v] = 0;
    }
    for (int v : ends.second)
    {
      loop_[v] = 1;
    }
    loopSize_[0] = static_cast<int>(ends.first.size());
    loopSize_[1] = static_cast<int>(ends.second.size());
    quadrics_.assign(input.vertexCount(), Quadric::Zero());
    for (int f = 0; f < input.faceCount(); ++f)
    {
      const Eigen::Vector3d a = input.V.row(input.F(f, 0)), b = input.V.row(input.F(f, 1)),
                            c = input.V.row(input.F(f, 2));
      const Eigen::Vector3d n = (b - a).cross(c - a);
      const double area = 0.5 * n.norm();
      if (area <= 0.0)
      {
        continue;
      }
      Eigen::Vector4d plane;
      plane << n.normalized(), -n.normalized().dot(a);
      const Quadric q = area * plane * plane.transpose();
      for (int k = 0; k < 3; ++k)
      {
        quadrics_[input.F(f, k)] += q;
      }
    }
    aliveVertices_ = input.vertexCount();
    version_.assign(input.vertexCount(), 0);
  }

  ProgressiveMesh run(const ProgressCallback& progress)
  {
    const ProgressRange report(progress, 0.0, 1.0);
    report.report(0.0, "simplifying the surface");
    const int total = aliveVertices_ - 6;
    for (int v = 0; v < input_.vertexCount(); ++v)
    {
      schedule(mesh_.vertex_handle(v));
    }
    int done = 0;
    while (aliveVertices_ > 6)
    {
      if (heap_.empty())
      {
        // The ordered pass stalled: look again at every vertex, in any order, without the
        // preference against folds.
        stalled_ = true;
        for (int v = 0; v < input_.vertexCount(); ++v)
        {
          if (!mesh_.status(mesh_.vertex_handle(v)).deleted())
          {
            schedule(mesh_.vertex_handle(v));
          }
        }
        if (heap_.empty())
        {
          throw TopologyError("the tube cannot be simplified below " +
                              std::to_string(aliveVertices_) +
                              " vertices without breaking it; it is not a valid tube");
        }
      }
      const Entry entry = heap_.top();
      heap_.pop();
      const VertexHandle v0 = mesh_.vertex_handle(entry.vertex);
      if (mesh_.status(v0).deleted() || entry.version != version_[entry.vertex])
      {
        continue;
      }
      const HalfedgeHandle h = mesh_.halfedge_handle(entry.halfedge);
      if (!legal(h))
      {
        schedule(v0);
        continue;
      }
      collapse(h);
      if (stalled_)
      {
        ++result_.unorderedCollapses;
      }
      if (++done % 4096 == 0)
      {
        report.report(static_cast<double>(done) / total, "simplifying the surface");
      }
    }
    return finish();
  }

private:
  struct Entry
  {
    double priority;
    int vertex;
    int halfedge;
    int version;
    bool operator<(const Entry& other) const
    {
      // std::priority_queue is a max-heap; order by smallest error, then smallest ids, so the
      // result does not depend on the heap's internals.
      if (priority != other.priority)
      {
        return priority > other.priority;
      }
      return vertex > other.vertex;
    }
  };

  double error(HalfedgeHandle h) const
  {
    const VertexHandle v0 = mesh_.from_vertex_handle(h), v1 = mesh_.to_vertex_handle(h);
    const Quadric q = quadrics_[v0.idx()] + quadrics_[v1.idx()];
    Eigen::Vector4d p;
    p << toEigen(mesh_.point(v1)), 1.0;
    // A small edge-length term breaks the ties of flat regions (zero quadric error) in favour
    // of short edges, which keeps valences moderate and the coarse levels well spread.
    const double length2 = (mesh_.point(v1) - mesh_.point(v0)).sqrnorm();
    return std::max(0.0, p.dot(q * p)) + kLengthWeight * length2 * length2;
  }

  static constexpr double kLengthWeight = 1e-3;

  bool legal(HalfedgeHandle h)
  {
    const VertexHandle v0 = mesh_.from_vertex_handle(h), v1 = mesh_.to_vertex_handle(h);
    if (!mesh_.is_collapse_ok(h))
    {
      return false;
    }
    // At least two faces at v0, and not the last two faces of a tetrahedron-like spike.
    if (mesh_.cw_rotated_halfedge_handle(mesh_.cw_rotated_halfedge_handle(h)) == h)
    {
      return false;
    }
    const int l0 = loop_[v0.idx()], l1 = loop_[v1.idx()];
    if (l0 >= 0)
    {
      // Condition 4: along the boundary, into the same boundary, which keeps three vertices.
      if (l1 != l0 || !mesh_.is_boundary(mesh_.edge_handle(h)) || loopSize_[l0] <= 3)
      {
        return false;
      }
    }
    if (trapsAVertex(v0, v1))
    {
      return false;
    }
    const FaceHandle fl = mesh_.face_handle(h);
    const FaceHandle fr = mesh_.face_handle(mesh_.opposite_halfedge_handle(h));
    const Eigen::Vector3d p1 = toEigen(mesh_.point(v1));
    for (auto face : mesh_.vf_range(v0))
    {
      if (face == fl || face == fr)
      {
        continue;
      }
      int corners[3];
      Eigen::Vector3d before[3], after[3];
      int k = 0;
      for (auto corner : mesh_.fv_range(face))
      {
        corners[k] = corner.idx();
        before[k] = toEigen(mesh_.point(corner));
        after[k] = corner == v0 ? p1 : before[k];
        if (corner == v0)
        {
          corners[k] = v1.idx();
        }
        ++k;
      }
      // Condition 3: no face with its three corners on one boundary.
      if (loop_[corners[0]] >= 0 && loop_[corners[0]] == loop_[corners[1]] &&
          loop_[corners[1]] == loop_[corners[2]])
      {
        return false;
      }
      // Condition 2: no degenerate face; and, until the ordered pass stalls, no face turned
      // over in space (a preference that keeps coarse levels close to the surface).
      const Eigen::Vector3d nb = (before[1] - before[0]).cross(before[2] - before[0]);
      const Eigen::Vector3d na = (after[1] - after[0]).cross(after[2] - after[0]);
      const double longest =
          std::max({(after[1] - after[0]).squaredNorm(), (after[2] - after[1]).squaredNorm(),
                    (after[0] - after[2]).squaredNorm()});
      if (na.norm() <= 1e-10 * longest || (!stalled_ && na.dot(nb) <= 0.0))
      {
        return false;
      }
    }
    return true;
  }

  // Whether collapsing v0 into v1 would leave an interior vertex whose neighbours all lie on one
  // boundary. No later collapse can remove such a vertex (each would make a face with its three
  // corners on that boundary), so the simplification could never reach the base mesh.
  bool trapsAVertex(VertexHandle v0, VertexHandle v1) const
  {
    const auto trapped =
        [this](VertexHandle w, VertexHandle removed, VertexHandle added, VertexHandle extra)
    {
      if (loop_[w.idx()] >= 0)
      {
        return false;
      }
      int loop = -2;
      const auto onOneLoop = [&](VertexHandle u)
      {
        const int l = loop_[u.idx()];
        if (l < 0 || (loop != -2 && l != loop))
        {
          return false;
        }
        loop = l;
        return true;
      };
      for (auto u : mesh_.vv_range(w))
      {
        if (u != removed && u != added && !onOneLoop(u))
        {
          return false;
        }
      }
      if (added.is_valid() && added != w && !onOneLoop(added))
      {
        return false;
      }
      if (extra.is_valid())
      {
        for (auto u : mesh_.vv_range(extra))
        {
          if (u != w && u != removed && !onOneLoop(u))
          {
            return false;
          }
        }
      }
      return true;
    };
    // v1 takes over v0's neighbours; each neighbour of v0 has v1 in place of v0.
    if (trapped(v1, v0, VertexHandle(), v0))
    {
      return true;
    }
    for (auto w : mesh_.vv_range(v0))
    {
      if (w != v1 && trapped(w, v0, v1, VertexHandle()))
      {
        return true;
      }
    }
    return false;
  }

  // Puts v's cheapest legal collapse on the heap. The errors are cheap and the legality checks
  // are not: the candidates are tried in order of error (ties in the order of the half-edges
  // around v), so only as many are checked as it takes to find a legal one.
  void schedule(VertexHandle v)
  {
    ++version_[v.idx()];
    candidates_.clear();
    for (auto h : mesh_.voh_range(v))
    {
      candidates_.push_back({error(h), static_cast<int>(candidates_.size()), h.idx()});
    }
    std::sort(candidates_.begin(), candidates_.end(),
              [](const Candidate& a, const Candidate& b)
              { return a.error < b.error || (a.error == b.error && a.order < b.order); });
    for (const Candidate& candidate : candidates_)
    {
      if (legal(mesh_.halfedge_handle(candidate.halfedge)))
      {
        heap_.push({candidate.error, v.idx(), candidate.halfedge, version_[v.idx()]});
        return;
      }
    }
  }

  struct Candidate
  {
    double error;
    int order;
    int halfedge;
  };
  std::vector<Candidate> candidates_;

  void collapse(HalfedgeHandle h)
  {
    const VertexHandle v0 = mesh_.from_vertex_handle(h), v1 = mesh_.to_vertex_handle(h);
    const FaceHandle fl = mesh_.face_handle(h);
    const FaceHandle fr = mesh_.face_handle(mesh_.opposite_halfedge_handle(h));
    VertexSplit split;
    split.vertex = v0.idx();
    split.parent = v1.idx();
    split.revivedFaces[0] = fl.is_valid() ? fl.idx() : -1;
    split.revivedFaces[1] = fr.is_valid() ? fr.idx() : -1;
    split.movedBegin = static_cast<int>(result_.movedFaces.size());
    std::vector<VertexHandle> ring;
    for (auto face : mesh_.vf_range(v0))
    {
      if (face != fl && face != fr)
      {
        result_.movedFaces.push_back(face.idx());
      }
    }
    for (auto w : mesh_.vv_range(v0))
    {
      ring.push_back(w);
    }
    split.movedEnd = static_cast<int>(result_.movedFaces.size());
    collapses_.push_back(split);

    if (loop_[v0.idx()] >= 0)
    {
      --loopSize_[loop_[v0.idx()]];
    }
    quadrics_[v1.idx()] += quadrics_[v0.idx()];
    mesh_.collapse(h);
    --aliveVertices_;
    for (VertexHandle w : ring)
    {
      schedule(w);
    }
  }

  ProgressiveMesh finish()
  {
    ProgressiveMesh& pm = result_;
    // Replay the collapses on the face rows to get the base connectivity.
    pm.baseFaces = input_.F;
    pm.baseFaceAlive.assign(input_.faceCount(), 1);
    for (const VertexSplit& c : collapses_)
    {
      for (int f : c.revivedFaces)
      {
        if (f >= 0)
        {
          pm.baseFaceAlive[f] = 0;
        }
      }
      for (int i = c.movedBegin; i < c.movedEnd; ++i)
      {
        auto row = pm.baseFaces.row(pm.movedFaces[i]);
        for (int k = 0; k < 3; ++k)
        {
          if (row[k] == c.vertex)
          {
            row[k] = c.parent;
          }
        }
      }
    }
    std::vector<char> alive(input_.vertexCount(), 1);
    for (const VertexSplit& c : collapses_)
    {
      alive[c.vertex] = 0;
    }
    for (int v = 0; v < input_.vertexCount(); ++v)
    {
      if (alive[v])
      {
        pm.baseVertices.push_back(v);
      }
    }
    pm.splits.assign(collapses_.rbegin(), collapses_.rend());
    return std::move(pm);
  }

  const TriangleMesh& input_;
  HalfedgeMesh mesh_;
  std::vector<int> loop_;
  int loopSize_[2] = {0, 0};
  std::vector<Quadric> quadrics_;
  std::vector<int> version_;
  std::priority_queue<Entry> heap_;
  std::vector<VertexSplit> collapses_;
  ProgressiveMesh result_;
  int aliveVertices_ = 0;
  bool stalled_ = false;
};

} // namespace

ProgressiveMesh buildProgressiveMesh(const TriangleMesh& mesh, const TubeEnds& ends,
                                     const ProgressCallback& progress)
{
  if (progress)
  {
    progress(0.0, "building the half-edge mesh");
  }
  Simplifier simplifier(mesh, ends);
  return simplifier.run(progress);
}

} // namespace tubular
