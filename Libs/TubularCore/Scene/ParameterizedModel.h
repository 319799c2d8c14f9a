#pragma once

#include "Mesh/TriangleMesh.h"
#include "Parameterization/CylindricalMap.h"
#include "Parameterization/TubeParameterization.h"

#include <vtkSmartPointer.h>

#include <string>

class vtkPolyData;

namespace tubular
{

/// The parameterized model modules exchange: the prepared surface with the arrays of
/// ArrayNames.h (coordinates, input vertex ids, distortions, length, method). Point data of
/// `input` (the triangulated model the parameterization was computed from) is carried over.
vtkSmartPointer<vtkPolyData> parameterizedPolyData(const TubeParameterization& result,
                                                   vtkPolyData* input);

/// Reads the surface and its map back from a parameterized model. Returns false, with the
/// reason in `problem`, when the model lacks the coordinates or the length.
bool readParameterizedModel(vtkPolyData* model, TriangleMesh& mesh, CylindricalMap& map,
                            std::string& problem);

} // namespace tubular
