#pragma once

#include <atomic>
#include <vtkObject.h>

#include <string>

class vtkTubularModelNode;
class vtkTubularParameterNode;
class vtkTubularScene;
class vtkTubularTableNode;
class vtkTubularVolumeNode;

/// Segmentation on scene nodes: a volume (CT) or label map in, a clean surface model out, ready
/// for CylParam (opened at both ends) or for shape analysis (closed). Shared by the modules and
/// the `tubular segment` command; no GUI code.
///
/// Settings are strings on a parameter node (names below). A preset fills the defaults:
///   colon  - CT colonography lumen: air <= -800 HU, the largest air component inside the body
///            (or the one at SeedPoint), parts touching diagonally separated, light smoothing,
///            opened at its two ends;
///   bone   - elongated bone in CT (§5.2): >= 700 HU, components under 50 voxels removed, 10
///            dilations and erosions, the largest component, opened at its principal axis' ends;
///   labels - label map: the voxels with the Labels values, the largest component, closed.
/// Any other parameter set on the node overrides the preset.
///
/// Progress: vtkCommand::ProgressEvent with a double* in [0, 1]; GetProgressText() names the step.
class vtkTubularSegmentationLogic : public vtkObject
{
public:
  static vtkTubularSegmentationLogic* New();
  vtkTypeMacro(vtkTubularSegmentationLogic, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  static constexpr const char* PresetParameter = "Preset";                 // colon|bone|labels
  static constexpr const char* LowerThresholdParameter = "LowerThreshold"; // "" = none
  static constexpr const char* UpperThresholdParameter = "UpperThreshold"; // "" = none
  static constexpr const char* LabelsParameter = "Labels";                 // "20,21"
  static constexpr const char* ClipBoxParameter = "ClipBox";               // 6 numbers, RAS
  static constexpr const char* MinimumComponentSizeParameter = "MinimumComponentSize"; // voxels
  static constexpr const char* ClosingIterationsParameter = "ClosingIterations";
  static constexpr const char* ComponentParameter = "Component";       // all|largest|inside|seed
  static constexpr const char* SeedPointParameter = "SeedPoint";       // 3 numbers, RAS
  static constexpr const char* FillCavitiesParameter = "FillCavities"; // true|false
  static constexpr const char* ManifoldRepairParameter = "ManifoldRepair";   // fill|carve
  static constexpr const char* SmoothingParameter = "Smoothing";             // 0..1
  static constexpr const char* TargetTrianglesParameter = "TargetTriangles"; // 0 = keep all
  static constexpr const char* OpeningParameter = "Opening";             // none|ends|axis|points
  static constexpr const char* OpeningPointsParameter = "OpeningPoints"; // 6 numbers, RAS
  static constexpr const char* OpeningRadiusParameter = "OpeningRadius"; // mm, 0 = automatic
  /// Electronic cleansing: tagged fluid from this value (HU) joins the lumen; "none" = off.
  static constexpr const char* TaggedFluidParameter = "TaggedFluid";
  /// mL: with component "inside", also keep every other inside component at least this large
  /// (the air segments of a collapsed colon), each opened at its ends; 0 keeps the largest only.
  static constexpr const char* SegmentMinimumVolumeParameter = "SegmentMinimumVolume";
  /// true (default): a surface to be opened has its handles repaired first; false refuses it.
  static constexpr const char* RepairHandlesParameter = "RepairHandles";

  /// Writes every setting of `preset` onto `parameters` (values already set are kept).
  void SetDefaultParameters(vtkTubularParameterNode* parameters, const char* preset = "colon");

  /// Segments the image of `input` into `output`. With no Preset parameter, a label map node
  /// uses "labels" and any other volume "colon". Returns true on success; on failure `output`
  /// is untouched and GetErrorMessage() says what was wrong with which input.
  bool Segment(vtkTubularVolumeNode* input, vtkTubularParameterNode* parameters,
               vtkTubularModelNode* output);

  /// Runs the pipeline once per lower threshold in `lowers` ("700,800,..."), as §5.2 compares
  /// candidate thresholds: adds one model per successful candidate to `scene` (named after the
  /// input and the threshold) and fills `table` with a row per candidate (threshold, voxels,
  /// components, triangles, genus, boundaries, valid tube, problem).
  bool CompareThresholds(vtkTubularVolumeNode* input, vtkTubularParameterNode* parameters,
                         const char* lowers, vtkTubularScene* scene, vtkTubularTableNode* table);

  /// The names of every setting above, separated by commas (for checking scripts' settings).
  static const char* GetParameterNames();

  /// Asks a run in progress (on another thread) to stop after its current step; the run then
  /// fails with a message that says it was cancelled and leaves its outputs untouched.
  void Cancel() { this->CancelRequested = true; }

  const char* GetErrorMessage() const { return this->ErrorMessage.c_str(); }
  /// The last run: time per step, topology, handles and openings (or the candidate table).
  const char* GetReport() const { return this->Report.c_str(); }
  double GetProgress() const { return this->Progress; }
  const char* GetProgressText() const { return this->ProgressText.c_str(); }

  /// Results of the last successful Segment.
  vtkGetMacro(NumberOfTriangles, long long);
  vtkGetMacro(NumberOfVoxels, long long);
  vtkGetMacro(NumberOfBoundaries, int);
  /// Segments of a colon that collapsed in places (0 when it is one), and the gaps between
  /// consecutive ones in mm, separated by commas.
  vtkGetMacro(NumberOfSegments, int);
  const char* GetSegmentGaps() const { return this->SegmentGaps.c_str(); }
  vtkGetMacro(NumberOfComponents, int);
  vtkGetMacro(NumberOfHandles, int);
  vtkGetMacro(Genus, int);

protected:
  vtkTubularSegmentationLogic() = default;
  ~vtkTubularSegmentationLogic() override = default;

private:
  void SetProgress(double fraction, const std::string& text);

  std::string ErrorMessage;
  std::atomic<bool> CancelRequested{false};
  std::string Report;
  std::string ProgressText;
  double Progress = 0.0;
  long long NumberOfTriangles = 0;
  long long NumberOfVoxels = 0;
  int NumberOfBoundaries = 0;
  int NumberOfSegments = 0;
  std::string SegmentGaps;
  int NumberOfComponents = 0;
  int NumberOfHandles = 0;
  int Genus = -1;

  vtkTubularSegmentationLogic(const vtkTubularSegmentationLogic&) = delete;
  void operator=(const vtkTubularSegmentationLogic&) = delete;
};
