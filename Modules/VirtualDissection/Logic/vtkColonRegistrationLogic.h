#pragma once

#include <vtkObject.h>

#include <atomic>
#include <memory>
#include <string>

class vtkTubularMarkupsNode;
class vtkTubularModelNode;
class vtkTubularParameterNode;

/// Prone-supine registration of two scans of one colon: the logic of the ColonRegistration CLI
/// and panel. No GUI code.
///
/// RegisterColons() maps the source colon's cylinder onto the target's (Registration/
/// ColonRegistration.h: folds, teniae and polyps as images of the flat domain, aligned along
/// and around at once, then refined by the cylindrical B-spline with its fold check). Either
/// model may be a plain surface (parameterized here with the chosen method, repaired first
/// when it needs it) or a parameterized model (CylParam's). Outputs, each optional:
///  - the source points found again on the target: same order, labels and descriptions; a
///    point is "uncertain" (said in its description, counted in GetNumberOfUncertainPoints())
///    when it lies beyond an end of either scan, or more than 5 mm off the source surface;
///  - the source's flat model (VirtualDissection's) with the correspondence per vertex: the
///    point arrays TargetFlatCoordinates (the target flat model's (angle, axial)),
///    TargetSurfacePosition (RAS mm) and RegistrationInside (1 where both scans hold the wall);
///  - the target's flat model.
/// WriteImage() then draws both wall images side by side with the matched folds and points.
class vtkColonRegistrationLogic : public vtkObject
{
public:
  static vtkColonRegistrationLogic* New();
  vtkTypeMacro(vtkColonRegistrationLogic, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// stretch (default) | conformal: how a plain surface is parameterized.
  static constexpr const char* MethodParameter = "Method";
  /// B-spline refinement levels, 0 to 5 (default 3; 0: the coarse alignment alone).
  static constexpr const char* LevelsParameter = "Levels";
  /// A surface of several segments: the one to register (1, 2, ...); 0 (default) the whole.
  static constexpr const char* SourceSegmentParameter = "SourceSegment";
  static constexpr const char* TargetSegmentParameter = "TargetSegment";
  void SetDefaultParameters(vtkTubularParameterNode* parameters);
  static const char* GetParameterNames();

  /// Returns true on success; on failure the outputs are untouched and GetErrorMessage() says
  /// why. `sourcePoints` may be null (no points to map); the output nodes may be null.
  bool RegisterColons(vtkTubularModelNode* source, vtkTubularModelNode* target,
                      vtkTubularParameterNode* parameters, vtkTubularMarkupsNode* sourcePoints,
                      vtkTubularMarkupsNode* targetPoints,
                      vtkTubularModelNode* sourceFlat = nullptr,
                      vtkTubularModelNode* targetFlat = nullptr);

  /// The last registration's picture (PNG): the source's wall image on the left, the target's
  /// on the right (the angle across, the length down, 1 pixel per mm or less for a long colon),
  /// lines between matched folds, each point a coloured ring in both (grey when uncertain). Needs
  /// no display. Returns false (GetErrorMessage()) without a registration or when the file
  /// cannot be written.
  bool WriteImage(const char* path);

  /// Asks a RegisterColons in progress to stop at its next progress report.
  void Cancel() { this->CancelRequested = true; }

  /// Where the source's first end lies along the target (mm along its centreline), the mean turn
  /// from the source's angle to the target's (degrees), the turn's range along the colon.
  double GetAxialOffset() const { return this->AxialOffset; }
  double GetAngularOffset() const { return this->AngularOffset; }
  double GetTwistRange() const { return this->TwistRange; }
  /// The registered wall images' mean difference (mm) and correlation, the contrast against the
  /// target read from its other end, and whether this is a poor match (no shared structure).
  double GetMeanResidual() const { return this->MeanResidual; }
  double GetCorrelation() const { return this->Correlation; }
  double GetContrast() const { return this->Contrast; }
  bool GetPoorMatch() const { return this->PoorMatch; }
  /// The target's first end is the source's last.
  bool GetReversed() const { return this->Reversed; }
  /// The smallest Jacobian determinant of the map (positive: one to one).
  double GetMinimumJacobian() const { return this->MinimumJacobian; }
  int GetNumberOfPoints() const { return this->Points; }
  int GetNumberOfUncertainPoints() const { return this->UncertainPoints; }

  const char* GetErrorMessage() const { return this->ErrorMessage.c_str(); }
  const char* GetReport() const { return this->Report.c_str(); }
  const char* GetProgressText() const { return this->ProgressText.c_str(); }

protected:
  vtkColonRegistrationLogic();
  ~vtkColonRegistrationLogic() override;

private:
  bool Fail(const std::string& message);
  void SetProgress(double fraction, const std::string& text);

  struct Run;
  std::unique_ptr<Run> Last;
  std::atomic<bool> CancelRequested{false};
  std::string ErrorMessage, Report, ProgressText;
  double AxialOffset = 0.0, AngularOffset = 0.0, TwistRange = 0.0, MeanResidual = 0.0;
  double Correlation = 0.0, Contrast = 0.0, MinimumJacobian = 0.0;
  bool PoorMatch = false, Reversed = false;
  int Points = 0, UncertainPoints = 0;

  vtkColonRegistrationLogic(const vtkColonRegistrationLogic&) = delete;
  void operator=(const vtkColonRegistrationLogic&) = delete;
};
