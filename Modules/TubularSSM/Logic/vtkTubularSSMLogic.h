#pragma once

#include <vtkObject.h>

#include <atomic>
#include <mutex>
#include <string>

class vtkTubularParameterNode;
class vtkTubularShapeModelNode;

/// The logic of the TubularSSM module: a statistical shape model with a correspondence
/// optimized by minimum description length, from a folder of segmentations (label maps, CT
/// volumes, DICOM series folders or surfaces), one subject per file. No GUI code.
///
/// The run has two stages. The per-subject stage (read, segment, repair handles, mirror left
/// subjects, open the ends, parameterize) is cached in the output folder under a digest of the
/// file and the settings, and runs in parallel over subjects; PrepareSubject() runs it for one
/// subject, for distributed runs. The groupwise stage (one first end, the mean length, B-spline
/// fits, rigid and non-rigid correspondence) writes the output folder: model.vtp, scores.csv,
/// subjects/, corresponded/, stages/, summary.json.
///
/// Progress: vtkCommand::ProgressEvent with a double* in [0, 1]; GetProgressText() names the
/// stage. Events come from the thread that made progress, one at a time.
class vtkTubularSSMLogic : public vtkObject
{
public:
  static vtkTubularSSMLogic* New();
  vtkTypeMacro(vtkTubularSSMLogic, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Names of the settings on the parameter node (values are strings).
  static constexpr const char* LevelsParameter = "Levels";                   // 0..5, default 3
  static constexpr const char* LandmarksParameter = "Landmarks";             // n_p at level 1
  static constexpr const char* RegularizationParameter = "Regularization";   // alpha_rho
  static constexpr const char* CutoffParameter = "Cutoff";                   // mm^2 per landmark
  static constexpr const char* MethodParameter = "Method";                   // stretch | conformal
  static constexpr const char* ThreadsParameter = "Threads";                 // 0: all cores
  static constexpr const char* UniformSamplingParameter = "UniformSampling"; // true | false
  /// Procrustes scaling: the model of shape without size (each subject scaled about its
  /// centroid to the mean centroid size; the sizes are kept and reported). true | false
  static constexpr const char* ScalingParameter = "Scaling";
  static constexpr const char* LabelParameter = "Label";                       // 0: largest label
  static constexpr const char* InputKindParameter = "InputKind";               // auto|labelmap|ct
  static constexpr const char* ThresholdParameter = "Threshold";               // HU, CT bone
  static constexpr const char* OpeningRadiusParameter = "OpeningRadius";       // mm, 0: automatic
  static constexpr const char* RepairResolutionParameter = "RepairResolution"; // mm, 0: auto
  static constexpr const char* ControlPointsParameter = "ControlPoints";       // around, 16
  static constexpr const char* FitSamplesParameter = "FitSamples";             // m_p, 10000
  static constexpr const char* MaxIterationsParameter = "MaxIterations";       // per stage

  /// Fills `parameters` with the default settings (keeps values already set).
  void SetDefaultParameters(vtkTubularParameterNode* parameters);
  /// The names of every setting above, separated by commas.
  static const char* GetParameterNames();

  /// Builds the model of the subjects in `inputFolder` (`subjectTable`: a CSV/TSV table, or
  /// nullptr / "" for inputFolder/subjects.csv when present) into `outputFolder`, and puts the
  /// model in `model` (may be nullptr). Returns true when a model was written; subjects that
  /// could not be prepared are skipped (GetNumberOfSkippedSubjects(), GetSkippedSubjects()).
  /// On failure (bad folder or table, fewer than 3 usable subjects, an output folder of other
  /// files) no model is written and GetErrorMessage() says why; the cache stays.
  bool BuildModel(const char* inputFolder, const char* subjectTable,
                  vtkTubularParameterNode* parameters, const char* outputFolder,
                  vtkTubularShapeModelNode* model = nullptr);

  /// The per-subject stage for subject `id` of `inputFolder` alone, cached in `outputFolder`
  /// (claimed first, see PrepareOutputFolder()). Returns false when the subject cannot be
  /// prepared (GetErrorMessage() says why; the failure is cached too).
  bool PrepareSubject(const char* inputFolder, const char* subjectTable, const char* id,
                      vtkTubularParameterNode* parameters, const char* outputFolder);
  /// Creates or accepts the output folder (empty, new, or written by this module) and marks it.
  bool PrepareOutputFolder(const char* outputFolder, const char* inputFolder);
  /// What a distributed preparation did before BuildModel() reads its cached results (JSON:
  /// "wallSeconds", "workers", "subjects": {id: {"seconds", "cached", "worker"}}), so that the
  /// next BuildModel() reports the workers' times and cache hits instead of its own reading of
  /// their cache. Used once: BuildModel() clears it.
  void SetDistributedPreparation(const char* json)
  {
    this->DistributedPreparation = json ? json : "";
  }
  /// The subjects of a folder, one "id<TAB>path" line each (sorted by id).
  const char* ListSubjects(const char* inputFolder, const char* subjectTable,
                           const char* outputFolder);

  /// Asks a running BuildModel() to stop at the next check; it then fails with "cancelled".
  void Cancel() { this->CancelRequested = true; }

  const char* GetErrorMessage() const { return this->ErrorMessage.c_str(); }
  /// A readable summary of the last run: subjects, skipped ones and why, stages.
  const char* GetReport() const { return this->Report.c_str(); }
  /// "id: reason" lines for the subjects of the last run that were skipped.
  const char* GetSkippedSubjects() const { return this->Skipped.c_str(); }
  /// One line for each thing the last run's user should know although a model was written: a
  /// stage that failed or ran with a lower fold barrier, an end order too close to call.
  const char* GetWarnings() const { return this->Warnings.c_str(); }
  const char* GetSubjectList() const { return this->SubjectList.c_str(); }
  double GetProgress() const { return this->Progress; }
  const char* GetProgressText() const { return this->ProgressText.c_str(); }
  vtkGetMacro(NumberOfModelledSubjects, int);
  vtkGetMacro(NumberOfSkippedSubjects, int);
  vtkGetMacro(NumberOfCachedSubjects, int);
  vtkGetMacro(DescriptionLength, double);
  vtkGetMacro(MeanLength, double);
  /// The mean's length in mm along the centres of its landmark rings (MeanLength is in radii).
  vtkGetMacro(MeanLengthMm, double);
  vtkGetMacro(NumberOfRepairedSubjects, int);
  /// False when a stage of the last run stopped at its iteration limit.
  vtkGetMacro(Converged, bool);
  /// The last line of the report: modelled, repaired, skipped, stages at their iteration limit.
  const char* GetSummaryLine() const { return this->SummaryLine.c_str(); }

protected:
  vtkTubularSSMLogic() = default;
  ~vtkTubularSSMLogic() override = default;

private:
  void SetProgress(double fraction, const std::string& text);
  bool Fail(const std::string& message);

  std::string ErrorMessage;
  std::string Report;
  std::string Skipped;
  std::string Warnings;
  std::string SubjectList;
  std::string ProgressText;
  double Progress = 0.0;
  int NumberOfModelledSubjects = 0;
  int NumberOfSkippedSubjects = 0;
  int NumberOfCachedSubjects = 0;
  double DescriptionLength = 0.0;
  double MeanLength = 0.0;
  double MeanLengthMm = 0.0;
  int NumberOfRepairedSubjects = 0;
  bool Converged = true;
  std::string SummaryLine;
  std::string DistributedPreparation;
  std::atomic<bool> CancelRequested{false};
  std::mutex ProgressMutex;

  vtkTubularSSMLogic(const vtkTubularSSMLogic&) = delete;
  void operator=(const vtkTubularSSMLogic&) = delete;
};
