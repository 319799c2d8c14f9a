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

/// How many segments a surface holds: the largest value of its cell array Segment (the air
/// segments of a colon that collapsed in places, numbered along the colon), 0 without one.
int segmentCount(vtkPolyData* polyData);

/// The cells of segment `segment` (1, 2, ...) with their points, point data and cell data
/// (unused points dropped). Throws InvalidInputError when there is no such segment, saying how
/// many there are.
vtkSmartPointer<vtkPolyData> segmentOf(vtkPolyData* polyData, int segment);

/// The surface a module works on, given its Segment setting (text; "" or "0": the whole
/// surface): the segment asked for, or the whole surface when it has one segment or none. Throws
/// InvalidInputError for a bad setting, or for a surface of several segments when none was
/// chosen (saying how many there are and how to choose).
vtkSmartPointer<vtkPolyData> chosenSegment(vtkPolyData* polyData, const char* segment);

/// A polydata with the mesh's points and triangles.
vtkSmartPointer<vtkPolyData> toPolyData(const TriangleMesh& mesh);

} // namespace tubular
