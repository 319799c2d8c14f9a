#pragma once

// How well a shape model's correspondence carries known features from subject to subject (for
// the known-correspondence tube population of Phantoms/FeatureTubes.h): the landmark nearest a
// feature on subject i, looked up on subject j, and its distance to j's feature, mean over the
// ordered pairs. Read from the files a TubularSSM run writes. Header-only.

#include "IO/MeshIO.h"
#include "IO/PhantomFiles.h"

#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <Eigen/Core>

#include <string>
#include <vector>

namespace tubular::test
{

/// The landmarks of each subject of a stage (corresponded/ when `stage` is empty, else
/// stages/<stage>/), in the subjects' input coordinates (RAS), in the order of `ids`.
inline std::vector<Eigen::Matrix<double, Eigen::Dynamic, 3>>
stageLandmarks(const std::string& model, const std::string& stage,
               const std::vector<std::string>& ids)
{
  std::vector<Eigen::Matrix<double, Eigen::Dynamic, 3>> out;
  for (const std::string& id : ids)
  {
    const std::string file =
        model + (stage.empty() ? "/corresponded/" : "/stages/" + stage + "/") + id + ".vtp";
    vtkSmartPointer<vtkPolyData> poly = readSurface(file);
    Eigen::Matrix<double, Eigen::Dynamic, 3> p(poly->GetNumberOfPoints(), 3);
    for (vtkIdType k = 0; k < poly->GetNumberOfPoints(); ++k)
    {
      double x[3];
      poly->GetPoint(k, x);
      p.row(k) << x[0], x[1], x[2];
    }
    out.push_back(p);
  }
  return out;
}

/// The mean transfer error (mm) of a feature given per subject (RAS, input coordinates).
inline double transferError(const std::vector<Eigen::Matrix<double, Eigen::Dynamic, 3>>& landmarks,
                            const std::vector<Eigen::Vector3d>& features)
{
  double sum = 0.0;
  int pairs = 0;
  for (size_t i = 0; i < landmarks.size(); ++i)
  {
    Eigen::Index k = 0;
    (landmarks[i].rowwise() - features[i].transpose()).rowwise().squaredNorm().minCoeff(&k);
    for (size_t j = 0; j < landmarks.size(); ++j)
    {
      if (j != i)
      {
        sum += (landmarks[j].row(k).transpose() - features[j]).norm();
        ++pairs;
      }
    }
  }
  return pairs ? sum / pairs : 0.0;
}

struct FeatureErrors
{
  double bump = 0.0, swelling = 0.0; // mm
};

/// Both features' transfer errors at a stage of a model of writeFeatureTubePopulation()'s tubes.
inline FeatureErrors featureErrors(const std::string& model, const std::string& stage,
                                   const std::vector<phantoms::FeatureTube>& tubes)
{
  std::vector<std::string> ids;
  std::vector<Eigen::Vector3d> bumps, swellings;
  for (int i = 0; i < static_cast<int>(tubes.size()); ++i)
  {
    ids.push_back(featureTubeId(i, static_cast<int>(tubes.size())));
    bumps.push_back(tubes[i].bumpTop);
    swellings.push_back(tubes[i].swellingCrest);
  }
  const auto landmarks = stageLandmarks(model, stage, ids);
  return {transferError(landmarks, bumps), transferError(landmarks, swellings)};
}

} // namespace tubular::test
