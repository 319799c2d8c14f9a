#pragma once

#include "Mesh/TriangleMesh.h"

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

/// Removes the faces around vertex v (its one-ring), keeping all vertices.
TriangleMesh withoutOneRing(const TriangleMesh& mesh, int v);

} // namespace tubular::phantoms
