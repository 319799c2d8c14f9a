#pragma once

#include "Mesh/TriangleMesh.h"

#include <vtkSmartPointer.h>

class vtkPolyData;

namespace tubular
{

/// The triangles of a polydata as a core mesh (points as they are; non-triangle polygons must
/// have been triangulated). Throws InvalidInputError when it has non-triangle polygons.
TriangleMesh toTriangleMesh(vtkPolyData* polyData);

/// Whether the polydata holds triangles only (no vertices, lines, strips or other polygons), so
/// that it needs no triangulation.
bool isTriangleSurface(vtkPolyData* polyData);

/// The polydata itself when isTriangleSurface(), else a copy with polygons and strips cut into
/// triangles and lines and vertices dropped (point, cell and field data follow).
vtkSmartPointer<vtkPolyData> trianglesOnly(vtkPolyData* polyData);

/// A polydata with the mesh's points and triangles.
vtkSmartPointer<vtkPolyData> toPolyData(const TriangleMesh& mesh);

} // namespace tubular
