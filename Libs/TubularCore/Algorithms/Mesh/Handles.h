#pragma once

#include "Mesh/MeshConnectivity.h"
#include "Mesh/TriangleMesh.h"

#include <Eigen/Core>

#include <vector>

namespace tubular
{

/// A closed loop on a surface that cannot be shrunk to a point: it runs around or through a
/// handle.
struct HandleLoop
{
  std::vector<int> vertices; // the loop, first vertex not repeated
  double length = 0.0;       // mm
  /// The loop vertex nearest the loop's centroid: where to look for the handle.
  Eigen::Vector3d location = Eigen::Vector3d::Zero();
};

/// For a closed, connected, orientable manifold of genus g, one short non-contractible loop per
/// handle (g loops, shortest first), to tell a user where a segmentation has a handle. The loops
/// are the shortest system of loops through one vertex (a shortest-path tree from it, and a
/// spanning tree of the dual graph that leaves out the edges of the shortest loops, after
/// Erickson and Whittlesey), each cut back to its cycle beyond the shared stem; the shorter
/// half of the 2g loops is returned. Empty for genus 0. The caller checks that the surface is a
/// closed manifold.
std::vector<HandleLoop> findHandleLoops(const TriangleMesh& mesh);

/// The same from the given root vertex, all 2g loops when `all` (shortest first); the paths
/// keep off the vertices `avoid` marks (#V or empty) wherever they can.
std::vector<HandleLoop> handleLoopsThrough(const TriangleMesh& mesh, const MeshConnectivity& c,
                                           int root, bool all, const std::vector<char>& avoid);

/// A closed surface with its handles cut off.
struct HandleCut
{
  TriangleMesh mesh;
  /// #V of `mesh`: the vertex of the input each stands for (-1 for a cap's centre).
  std::vector<int> sourceVertex;
  /// #F of `mesh`: the input face each stands for (-1 for a cap's face).
  std::vector<int> sourceFace;
  /// The loop each handle was cut along (input vertex ids, length, where).
  std::vector<HandleLoop> cuts;
};

/// Removes the handles of a closed, connected, orientable manifold one by one: each is cut
/// along the shortest non-contractible loop found near it (loops through vertices sampled on
/// its loops, see handleLoopsThrough), both sides of the cut are drawn a little apart and each
/// closed by a fan. The surface elsewhere is unchanged, so the repair is exact away from the
/// handles: a bridge between folds that touch is cut at its narrowest, a tunnel closed where it
/// is narrowest. Vertices that `avoid` marks (#V, may be empty) are kept off the loops (a cap
/// added to close a tube's end). Throws TopologyError when the surface is not such a manifold
/// or a cut does not lower the genus.
HandleCut cutHandles(const TriangleMesh& mesh, const std::vector<char>& avoid = {},
                     int candidatesPerHandle = 48);

} // namespace tubular
