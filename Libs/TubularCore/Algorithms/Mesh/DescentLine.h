#pragma once

#include "Mesh/MeshConnectivity.h"
#include "Mesh/SurfacePoint.h"
#include "Mesh/TriangleMesh.h"

#include <Eigen/Core>

#include <vector>

namespace tubular
{

/// Traces the line of steepest descent of a piecewise-linear function over the faces, from
/// vertex `start` until it reaches a vertex with stop[v] != 0 or a boundary edge between two
/// such vertices. Inside a face the line follows the face's constant gradient; where the
/// gradients of two faces meet head-on it runs along their common edge; from a vertex it
/// leaves through the face of steepest descent (or along the steepest descending edge).
/// Crossings within `snap` (a fraction of the edge length) of a vertex snap onto it, except
/// onto vertices with avoid[v] != 0. Returns the points from start to end. Throws SolverError
/// when the line gets stuck (no descending direction).
std::vector<SurfacePoint> traceDescentLine(const TriangleMesh& mesh,
                                           const MeshConnectivity& connectivity,
                                           const Eigen::VectorXd& field, int start,
                                           const std::vector<char>& stop,
                                           const std::vector<char>& avoid, double snap = 0.02);

/// Gradient of the piecewise-linear function `field` on face f (a vector in the face's plane).
Eigen::Vector3d faceGradient(const TriangleMesh& mesh, const Eigen::VectorXd& field, int f);

} // namespace tubular
