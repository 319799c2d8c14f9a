#pragma once

// A printable plate from a plate template: the template patch (the bone side, its triangles
// facing away from the bone) offset by a gap and given a thickness, closed along its border.

#include "Mesh/TriangleMesh.h"

namespace tubular::plates
{

/// The solid between the template offset by `gap` and by `gap + thickness` (mm) along its
/// vertex normals (area-weighted, pointing away from the bone), closed by walls along every
/// border edge: one closed, manifold, consistently oriented surface with outward normals.
/// Throws InvalidInputError for a patch that is not a manifold with border, a non-positive
/// thickness or a negative gap.
TriangleMesh solidPlate(const TriangleMesh& patch, double gap, double thickness);

/// The volume enclosed by a closed, outward-oriented surface (divergence theorem), mm^3.
double enclosedVolume(const TriangleMesh& mesh);

} // namespace tubular::plates
