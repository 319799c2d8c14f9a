#pragma once

#include "Mesh/TriangleMesh.h"
#include "Unfolding/Centreline.h"
#include "Unfolding/FlatMesh.h"

#include <Eigen/Core>

namespace tubular
{

/// #V by 3 unit normals for the flat mesh giving centreline-view shading (§4.2.3, Fig. 4.1):
/// rendered in parallel projection along -z with one headlight, each flat vertex gets the
/// lighting its surface point has when seen, and lit, from its centreline point c(t). That
/// lighting depends only on the angle theta between the normal facing the viewer and the view
/// direction, so the flat normal is (sin theta, 0, cos theta); theta > 90 degrees (a point the
/// centreline sees from behind) gives a normal facing away, which renders dark.
/// `surfaceNormals` holds one outward unit normal (pointing away from the lumen) per flat
/// vertex, e.g. from vertexNormals() or from the image gradient.
Eigen::MatrixX3d centrelineViewNormals(const FlatMesh& flat, const Eigen::MatrixX3d& surfaceNormals,
                                       const Centreline& centreline);

/// Area-weighted outward vertex normals of a mesh, #V by 3.
Eigen::MatrixX3d vertexNormals(const TriangleMesh& mesh);

/// Per-vertex normals of the input mesh carried to the flat mesh's vertices (inserted cut points
/// interpolate along their edge).
Eigen::MatrixX3d flatSurfaceNormals(const FlatMesh& flat, const Eigen::MatrixX3d& meshNormals);

} // namespace tubular
