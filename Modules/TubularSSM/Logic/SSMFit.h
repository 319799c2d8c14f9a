#pragma once

// A new subject fitted to an existing TubularSSM model, the clinical question "is this bone
// unusual?": the subject is prepared as the model's subjects were, corresponded to the model
// (rigid, then the model's levels, the model's subjects held fixed), and described by its
// coefficients in standard deviations of the modes, its Mahalanobis distance and the residual
// distance of each landmark to the model's best reconstruction.

#include "Core/Progress.h"

#include <Eigen/Core>

#include <functional>
#include <string>
#include <vector>

namespace tubular::ssm
{

struct FitSettings
{
  /// 'L': mirrored for the model, as the model's left subjects were; 'R'; '?': both tried, the
  /// one with the lower description length kept (a left bone fitted as a right one looks
  /// pathological).
  char side = '?';
  int threads = 0;
  ProgressCallback progress;
  std::function<bool()> keepGoing;
};

struct FitResult
{
  std::string id;
  Eigen::VectorXd coefficients; // b_j / sqrt(lambda_j), every mode of the model
  int modesUsed = 0;            // the modes holding 99 % of the variance
  double mahalanobis = 0.0;     // sqrt(sum of the squares above over those modes)
  /// How many of the model's subjects lie farther from the mean (in-sample; a rough reference).
  int subjectsFarther = 0;
  int subjects = 0;
  double residualMean = 0.0, residualMax = 0.0; // mm, landmarks to the reconstruction
  double descriptionLengthBefore = 0.0, descriptionLength = 0.0; // of the model with the subject
  bool endsSwapped = false;
  char side = 'R'; // the side the subject was fitted as
  /// In a model of shape without size (Procrustes scaling): the factor the subject's landmarks
  /// were scaled by about their centroid (1 otherwise).
  double scale = 1.0;
  bool sideGiven = false; // false: both were tried
  /// Of the side not kept (when both were tried).
  double otherSideMahalanobis = 0.0, otherSideResidualMean = 0.0, otherSideDescriptionLength = 0.0;
  /// A level that could not proceed (the fit then keeps the level before it).
  std::vector<std::string> warnings;
  std::string report;
};

/// Fits `surfacePath` (a surface, label map, CT volume or DICOM folder) to the model in
/// `modelFolder` and writes `outputFolder` (new, empty or written by this command): fit.vtp (the
/// subject at the model's landmarks in its own coordinates, with field SubjectToModel and point
/// arrays Residual and ModelFramePosition), fit.json and coefficients.csv. Throws InvalidInputError
/// naming the input.
FitResult fitSubject(const std::string& modelFolder, const std::string& surfacePath,
                     const FitSettings& settings, const std::string& outputFolder);

} // namespace tubular::ssm
