#pragma once

#include <vtkObject.h>

#include <atomic>
#include <string>

class vtkTubularParameterNode;
class vtkTubularShapeModelNode;

/// The analysis of a TubularSSM model (the TubularSSMAnalysis command): model quality
/// (compactness, reconstruction, generalization, specificity with their standard errors), the
/// shape space (mean +- 3 SD of the first modes, the subjects' coefficients by group, the
/// landmark covariance) and group differences per landmark (Hotelling T², permutation p-values,
/// Benjamini-Hochberg FDR), written as a report folder: index.html, quality.csv, groups.vtp and
/// groups-<A>-vs-<B>.vtp, covariance.vtp, mode surfaces, pictures. No GUI code.
class vtkTubularSSMAnalysisLogic : public vtkObject
{
public:
  static vtkTubularSSMAnalysisLogic* New();
  vtkTypeMacro(vtkTubularSSMAnalysisLogic, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  static constexpr const char* GroupAParameter = "GroupA"; // "" : automatic
  static constexpr const char* GroupBParameter = "GroupB";
  static constexpr const char* TestParameter = "Test";                 // auto|unpaired|paired
  static constexpr const char* PermutationsParameter = "Permutations"; // 10000
  static constexpr const char* AlphaParameter = "Alpha";               // 0.05
  static constexpr const char* SeedParameter = "Seed";                 // 1
  static constexpr const char* ModesParameter = "Modes";     // quality up to (0: 99 % variance)
  static constexpr const char* SamplesParameter = "Samples"; // specificity, 200
  static constexpr const char* ShapeModesParameter = "ShapeModes"; // mean +- 3 SD, 3
  static constexpr const char* QualityParameter = "Quality";       // true | false
  static constexpr const char* PicturesParameter = "Pictures";     // true | false
  static constexpr const char* ThreadsParameter = "Threads";       // 0: all cores
  /// A numeric column of the subject table to regress the shape on ("": none).
  static constexpr const char* CovariateParameter = "Covariate";

  void SetDefaultParameters(vtkTubularParameterNode* parameters);
  static const char* GetParameterNames();

  /// Analyzes the model in `modelFolder` into `outputFolder` (new, empty, or written by this
  /// command before). `subjectTable` ("" or nullptr: the groups and pairs stored in the model)
  /// gives groups and pairs by id. Returns false with GetErrorMessage() naming the input; then
  /// nothing is written.
  bool Analyze(const char* modelFolder, const char* subjectTable,
               vtkTubularParameterNode* parameters, const char* outputFolder);

  /// The same for a ShapeModel node of the scene (as TubularSSM fills it: its attribute
  /// TubularSSM.OutputFolder names the model folder).
  bool AnalyzeNode(vtkTubularShapeModelNode* model, const char* subjectTable,
                   vtkTubularParameterNode* parameters, const char* outputFolder);

  /// Fits a new subject (a surface, label map, CT volume or DICOM folder; `side` "L" mirrors it
  /// as the model's left subjects were, "R" does not, "" or "both" tries both and keeps the one
  /// of lower description length) to the model in `modelFolder`: it is prepared as the
  /// model's subjects were and corresponded to the model with the model's subjects fixed.
  /// Writes `outputFolder` (fit.vtp with the Residual of each landmark, fit.json,
  /// coefficients.csv). Returns false with GetErrorMessage() naming the input.
  bool FitSubject(const char* modelFolder, const char* subject, const char* side,
                  const char* outputFolder, int threads = 0);
  /// Of the last FitSubject(): the Mahalanobis distance in the model's modes and the mean
  /// residual distance (mm) to the model's reconstruction.
  vtkGetMacro(Mahalanobis, double);
  vtkGetMacro(ResidualMean, double);
  /// "L" or "R": the side the last FitSubject() fitted the subject as (both are tried when the
  /// side is not given).
  const char* GetFittedSide() const { return this->FittedSide.c_str(); }

  void Cancel() { this->CancelRequested = true; }
  const char* GetErrorMessage() const { return this->ErrorMessage.c_str(); }
  const char* GetReport() const { return this->Report.c_str(); }
  /// One line for each thing the last run's user should know although it succeeded (a picture
  /// that could not be drawn, a level of a fit that could not proceed).
  const char* GetWarnings() const { return this->Warnings.c_str(); }
  const char* GetProgressText() const { return this->ProgressText.c_str(); }
  vtkGetMacro(NumberOfComparisons, int);
  /// Significant landmarks of the first comparison.
  vtkGetMacro(NumberOfDiscoveries, int);

protected:
  vtkTubularSSMAnalysisLogic() = default;
  ~vtkTubularSSMAnalysisLogic() override = default;

private:
  std::string ErrorMessage, Report, Warnings, ProgressText;
  int NumberOfComparisons = 0, NumberOfDiscoveries = 0;
  double Mahalanobis = 0.0, ResidualMean = 0.0;
  std::string FittedSide;
  std::atomic<bool> CancelRequested{false};

  vtkTubularSSMAnalysisLogic(const vtkTubularSSMAnalysisLogic&) = delete;
  void operator=(const vtkTubularSSMAnalysisLogic&) = delete;
};
