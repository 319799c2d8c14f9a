#pragma once

#include "Mesh/TriangleMesh.h"

#include <vtkSmartPointer.h>

class vtkPolyData;

namespace tubular
{

/// The triangles of a polydata as a core mesh (points as they are; non-triangle polygons must
/// have been triangulated). Throws InvalidInputError when it has non-triangle polygons.
TriangleMesh toTriangleMesh(vtkPolyData* polyData);

/// A polydata with the mesh's points and triangles.
vtkSmartPointer<vtkPolyData> toPolyData(const TriangleMesh& mesh);

} // namespace tubular
