#pragma once

#include "Unfolding/FlatMesh.h"

#include <Eigen/Core>
#include <vtkSmartPointer.h>

#include <string>

class vtkPolyData;

namespace tubular
{

/// The flat model modules exchange: the unfolded rectangle (vertex (angle, axial, 0) times
/// `scale`), centreline-view point normals, the point arrays SurfacePosition, SurfaceNormal and
/// CylindricalCoordinates, the cell arrays of `parameterized` carried to the faces they come
/// from, and in field data the cylinder length and the scale (names in ArrayNames.h).
vtkSmartPointer<vtkPolyData> flatPolyData(const FlatMesh& flat, const Eigen::MatrixX3d& shading,
                                          const Eigen::MatrixX3d& surfaceNormals,
                                          vtkPolyData* parameterized, double scale);

/// Reads a flat model back (plane in parameter units, surface points, normals). Returns false,
/// with the reason in `problem`, when the model is not a flat model.
bool readFlatModel(vtkPolyData* model, FlatMesh& flat, Eigen::MatrixX3d& surfaceNormals,
                   double& scale, std::string& problem);

} // namespace tubular
