#pragma once

#include "Unfolding/FlatMesh.h"

#include <Eigen/Core>
#include <vtkSmartPointer.h>

#include <array>
#include <string>
#include <vector>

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
/// The same for a flat mesh of several strips (layOutStrips): one parameterized piece per strip,
/// whose cell data its faces carry (the arrays every piece has), and the strip table and the
/// cell array Strip.
vtkSmartPointer<vtkPolyData> flatPolyData(const FlatMesh& flat, const Eigen::MatrixX3d& shading,
                                          const Eigen::MatrixX3d& surfaceNormals,
                                          const std::vector<vtkPolyData*>& parameterized,
                                          double scale);

/// The strips of a flat model of several (empty for a single rectangle). Throws
/// InvalidInputError for a damaged table.
std::vector<FlatStrip> readFlatStrips(vtkPolyData* model);

/// What strip k shows, for its label: "segment 2" among several segments' strips, "32-68 %" (of
/// the length) among one segment's.
std::string stripLabel(const std::vector<FlatStrip>& strips, size_t k);

/// The box of a flat model's plane in plane units (its coordinates / FlatScale): [0, 2*pi] x
/// [0, h] for a single rectangle.
std::array<Eigen::Vector2d, 2> flatExtent(vtkPolyData* model);

/// Reads a flat model back (plane in parameter units, surface points, normals). Returns false,
/// with the reason in `problem`, when the model is not a flat model.
bool readFlatModel(vtkPolyData* model, FlatMesh& flat, Eigen::MatrixX3d& surfaceNormals,
                   double& scale, std::string& problem);

} // namespace tubular
