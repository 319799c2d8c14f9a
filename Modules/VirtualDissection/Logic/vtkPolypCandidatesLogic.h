#pragma once

#include <vtkObject.h>

#include <atomic>
#include <memory>
#include <string>

class vtkTubularMarkupsNode;
class vtkTubularModelNode;
class vtkTubularParameterNode;

/// Polyp candidates (computer-aided detection) on a colon surface: the logic of the
/// PolypCandidates CLI and panel. No GUI code.
///
/// Detect() writes one control point per candidate at its top (the point farthest into the
/// lumen), labelled in rank order ("1", "2", ...), its size (the diameter at its base), height
/// and score in the point's description; and, when given, the model with the per-vertex arrays
/// ShapeIndex, Curvedness and PolypLikelihood (a flat model unfolded from it shows them).
class vtkPolypCandidatesLogic : public vtkObject
{
public:
  static vtkPolypCandidatesLogic* New();
  vtkTypeMacro(vtkPolypCandidatesLogic, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// mm, default 6: candidates measured more than 1 mm smaller are dropped (6 mm: the size from
  /// which polyps are reported; the size is measured to about 1 mm).
  static constexpr const char* MinimumSizeParameter = "MinimumSize";
  /// low | medium (default) | high: fewer false candidates, or more polyps found.
  static constexpr const char* SensitivityParameter = "Sensitivity";
  /// A surface of several segments: the one to search (1, 2, ...); 0 (default) searches all.
  static constexpr const char* SegmentParameter = "Segment";
  void SetDefaultParameters(vtkTubularParameterNode* parameters);
  static const char* GetParameterNames();

  /// Returns true on success; on failure the outputs are untouched and GetErrorMessage() says
  /// why. Point descriptions read "size 8.1 mm, height 2.4 mm, score 0.91 (segment 2)".
  bool Detect(vtkTubularModelNode* input, vtkTubularParameterNode* parameters,
              vtkTubularMarkupsNode* candidates, vtkTubularModelNode* outputModel = nullptr);

  /// Asks a Detect in progress to stop at its next progress report.
  void Cancel() { this->CancelRequested = true; }

  int GetNumberOfCandidates() const { return this->Candidates; }
  /// How many cap-like regions were examined and why the others were dropped.
  int GetNumberOfRegions() const { return this->Regions; }
  const char* GetErrorMessage() const { return this->ErrorMessage.c_str(); }
  const char* GetReport() const { return this->Report.c_str(); }
  const char* GetProgressText() const { return this->ProgressText.c_str(); }

protected:
  vtkPolypCandidatesLogic();
  ~vtkPolypCandidatesLogic() override;

private:
  bool Fail(const std::string& message);
  void SetProgress(double fraction, const std::string& text);

  std::atomic<bool> CancelRequested{false};
  std::string ErrorMessage, Report, ProgressText;
  int Candidates = 0, Regions = 0;

  vtkPolypCandidatesLogic(const vtkPolypCandidatesLogic&) = delete;
  void operator=(const vtkPolypCandidatesLogic&) = delete;
};
