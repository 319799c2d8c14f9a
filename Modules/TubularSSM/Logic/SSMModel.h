#pragma once

// The groupwise stage of TubularSSM and the output folder: one first end for the population,
// domains rescaled to the mean length, B-spline fits, the correspondence, and the files the
// analysis and plate modules read (model.vtp, scores.csv, subjects/, corresponded/, stages/,
// summary.json).

#include "SSMPreparation.h"
#include "SSMSubjects.h"
#include "Shape/Correspondence.h"

#include <vtkSmartPointer.h>

#include <functional>
#include <string>
#include <vector>

class vtkPolyData;

namespace tubular::ssm
{

/// The file that marks a folder as written by TubularSSM and lists its files (IO/OutputFolder.h).
inline constexpr const char* kMarkerFile = ".tubularssm";
/// The prepared subjects' cache inside the output folder.
inline constexpr const char* kCacheFolder = "cache";

/// Makes `folder` ready for output: accepts it when it is empty or holds only what TubularSSM
/// wrote and none of `inputs` (the input folder, the table), or creates it (its parent must
/// exist) marked as incomplete, so that the cache of prepared subjects can live in it until a
/// model is written. Throws InvalidInputError otherwise; a folder of other files is never
/// emptied.
void claimOutputFolder(const std::string& folder, const std::vector<std::string>& inputs);

struct ModelSettings
{
  shape::CorrespondenceSettings correspondence;
  int controlPoints = 16; // around; along = round(16 h / 2 pi) (errata E20)
  int fitSamples = 10000; // m_p
  /// Procrustes scaling of the model (not of the correspondence): each subject's landmarks
  /// scaled about their centroid to the mean centroid size before the point distribution model.
  bool scaling = false;
};

struct ModelResult
{
  vtkSmartPointer<vtkPolyData> model; // the mean with its modes (RAS), as written to model.vtp
  int modelled = 0;
  double descriptionLength = 0.0;
  double meanLength = 0.0;   // cylinder radii (the map's cylinder has radius 1)
  double meanLengthMm = 0.0; // the mean along the centres of its landmark rings
  std::string note;
  /// What the user should be told on stderr as well: stages that failed or ran with a lower
  /// barrier, end orders too close to call or contradicting the table.
  std::vector<std::string> warnings;
  std::string report; // a readable summary
  /// The report's last line: modelled, repaired (why, how far), skipped, stages at their cap.
  std::string summaryLine;
  int repaired = 0;
  bool converged = true; // no stage stopped at its iteration limit
};

/// Runs the groupwise stage on the prepared subjects (all `ok`), writes the output folder (staged
/// beside it and put in place whole, its cache/ kept) and returns the model. `skipped` lists the
/// subjects left out and why (for summary.json). `preparationSeconds` is reported. Throws
/// InvalidInputError for fewer than 3 subjects.
ModelResult buildModel(const std::vector<SubjectRecord>& records,
                       std::vector<PreparedSubject>& prepared,
                       const std::vector<std::pair<std::string, std::string>>& skipped,
                       const ModelSettings& settings, const std::string& outputFolder,
                       const nlohmann::json& runInformation);

} // namespace tubular::ssm
