#pragma once

#include "Mesh/TriangleMesh.h"
#include "Phantoms/TubePhantoms.h"

#include <Eigen/Core>

#include <array>

namespace tubular::phantoms
{

/// Surfaces that are not tubes, for tests of the refusals. Each is small and deterministic.

/// A cylinder (radius 1, length 4) with a hole in its side: three boundary loops.
TriangleMesh cylinderWithSideHole();

/// A torus with two holes: two boundary loops but genus 1 (a tube with a handle).
TriangleMesh torusWithTwoHoles();

/// A cylinder with one extra triangle hinged on an interior edge (a non-manifold edge).
TriangleMesh cylinderWithFin();

/// Two disjoint cylinders.
TriangleMesh twoCylinders();

/// A closed torus (genus 1, no boundary).
TriangleMesh torus(double major = 3.0, double minor = 1.0, int around = 24, int along = 48);

/// A bridge between the walls at surface points `a` and `b`: the faces within `footRadius` of
/// each are removed and the two holes joined by a tube across the space between them, of radius
/// `footRadius` at the walls narrowing to `neckRadius` halfway (as folds that touch leave in a
/// segmentation: a handle). The faces are oriented as the input's. `rings` tube rings.
TriangleMesh withBridge(const TriangleMesh& mesh, const Eigen::Vector3d& a,
                        const Eigen::Vector3d& b, double footRadius, double neckRadius,
                        int rings = 24);

/// The surface with each boundary loop closed by a fan around its centroid.
TriangleMesh withCappedEnds(const TriangleMesh& mesh);

/// The colon phantom with a fold that touches the opposite wall halfway along (a handle: a
/// bridge whose neck is `neckRadius` mm), closed at both ends when `closed`. `bridgeEnds`
/// receives the two wall points the bridge joins.
TriangleMesh colonWithTouchingFolds(const ColonSpec& spec, bool closed, double neckRadius,
                                    std::array<Eigen::Vector3d, 2>* bridgeEnds = nullptr);

/// Removes the faces around vertex v (its one-ring), keeping all vertices.
TriangleMesh withoutOneRing(const TriangleMesh& mesh, int v);

} // namespace tubular::phantoms
