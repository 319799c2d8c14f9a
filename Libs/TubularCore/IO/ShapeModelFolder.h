#pragma once

// The folder a TubularSSM run writes, as the modules that build on a shape model read it:
// model.vtp (the mean on the landmark grid, the modes, the subjects' coefficients) and
// corresponded/<id>.vtp (each subject at the model's landmarks, with its pose).

#include "Mesh/TriangleMesh.h"

#include <vtkSmartPointer.h>

#include <Eigen/Core>

#include <string>
#include <vector>

class vtkPolyData;

namespace tubular
{

struct ShapeModelFolder
{
  std::string folder;
  vtkSmartPointer<vtkPolyData> model; // model.vtp as read (RAS)
  TriangleMesh mean;                  // the mean landmarks and the grid's triangles, RAS
  Eigen::Matrix<double, Eigen::Dynamic, 2> parameters; // angle, axial of each landmark
  double length = 0.0;                                 // h
  std::vector<std::string> ids, groups, sides, pairs;
  Eigen::VectorXd variances;    // lambda_j
  Eigen::MatrixXd coefficients; // n_s x modes, in units of sqrt(lambda_j)
  /// Each subject's landmarks in the model frame (RAS), n_p x 3, in the order of `ids`.
  std::vector<Eigen::Matrix<double, Eigen::Dynamic, 3>> subjects;
  /// Each subject's map from its input coordinates into the model frame (RAS, 4 x 4).
  std::vector<Eigen::Matrix4d> toModel;
  /// A model built with Procrustes scaling: the factor each subject's landmarks were scaled by
  /// about their centroid before the modes were computed (empty: no scaling). `subjects` keep
  /// their true size; shapeOf() gives them as the modes see them.
  Eigen::VectorXd scales;
  int landmarkCount() const { return mean.vertexCount(); }
  int subjectCount() const { return static_cast<int>(ids.size()); }
};

/// Whether `folder` was written by TubularSSM (it carries the marker file).
bool isShapeModelFolder(const std::string& folder);

/// Reads a TubularSSM output folder. Throws InvalidInputError naming the folder and what is
/// missing or inconsistent (no marker, no model.vtp, a subject file with another landmark count).
/// `withSubjects` = false reads model.vtp only.
ShapeModelFolder readShapeModelFolder(const std::string& folder, bool withSubjects = true);

/// Subject i's landmarks as the model's modes see them: scaled about their centroid by
/// `scales(i)` in a model built with Procrustes scaling, else as they are.
Eigen::Matrix<double, Eigen::Dynamic, 3> shapeOf(const ShapeModelFolder& model, int i);

/// Where the model's parameter domain lies on the mean, in anatomical words of the model frame
/// (RAS; the largest component of a direction names it): "axial 0: the inferior end", "axial 1:
/// the superior end", "0 faces anterior, pi/2 left" (the direction angle 0 and a quarter turn
/// point to at the middle ring). Empty when the landmarks are not a regular grid.
struct ModelOrientation
{
  std::string bottomEnd, topEnd, angleZero;
};
ModelOrientation modelOrientation(const ShapeModelFolder& model);

/// Subject i's own surface (subjects/<id>.vtp) in the model frame. Throws InvalidInputError
/// when the file is missing or unreadable.
TriangleMesh subjectSurface(const ShapeModelFolder& model, int i);

} // namespace tubular
