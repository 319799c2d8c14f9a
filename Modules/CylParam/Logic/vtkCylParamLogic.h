#pragma once

#include <atomic>
#include <vtkObject.h>

#include <string>

class vtkTubularModelNode;
class vtkTubularParameterNode;

/// The logic of the CylParam module: maps a tube-shaped model onto a cylinder of optimal
/// length. It reads a model node and the module's parameter node and writes the parameterized
/// model (and optionally a textured display copy) to output model nodes. No GUI code.
///
/// The output model is the prepared surface (oriented outward, opened if asked, ears flipped)
/// with the point array CylindricalCoordinates (angle, axial), the point array InputVertexId,
/// the cell arrays of the four distortions, and in field data the cylinder length, the method
/// and the distortion totals (names in Scene/ArrayNames.h). A surface with handles or touching
/// sheets is repaired first (Segmentation/SurfaceRepair.h) unless Repair is false: the output is
/// then the repaired surface, InputVertexId names the nearest input vertex, and field data
/// SurfaceRepair says what was done.
///
/// Progress: vtkCommand::ProgressEvent with a double* in [0, 1]; GetProgressText() names the
/// stage.
class vtkCylParamLogic : public vtkObject
{
public:
  static vtkCylParamLogic* New();
  vtkTypeMacro(vtkCylParamLogic, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Names of the settings on the parameter node (values are strings).
  static constexpr const char* MethodParameter = "Method";     // stretch | conformal | haker
  static constexpr const char* OpenEndsParameter = "OpenEnds"; // true | false
  static constexpr const char* OpeningRadiusParameter = "OpeningRadius"; // mm, 0 = automatic
  static constexpr const char* OpeningPointsParameter = "OpeningPoints"; // 6 numbers, RAS
  static constexpr const char* FirstEndPointParameter = "FirstEndPoint"; // 3 numbers, RAS
  static constexpr const char* PinsParameter = "Pins"; // "vertex,angle,axial;..." (input ids)
  static constexpr const char* SeamStartVertexParameter = "SeamStartVertex"; // input id, -1
  /// true: keep a map that reverses triangles (otherwise it is a failure).
  static constexpr const char* AllowFlippedTrianglesParameter = "AllowFlippedTriangles";
  /// true (default): a surface with handles or touching sheets is repaired (voxelized and
  /// extracted again, before it is opened); false refuses it.
  /// A surface of several segments (cell array Segment, a colon that collapsed in places): the
  /// one to take, 1, 2, ...; 0 (default) takes the whole surface and refuses several segments.
  static constexpr const char* SegmentParameter = "Segment";
  static constexpr const char* RepairParameter = "Repair";
  static constexpr const char* RepairVoxelSizeParameter = "RepairVoxelSize"; // mm, 0 = automatic

  /// The method used when the parameter node does not name one.
  static constexpr const char* DefaultMethod = "stretch";

  /// Fills `parameters` with the default settings (keeps values already set).
  void SetDefaultParameters(vtkTubularParameterNode* parameters);

  /// Parameterizes the model of `input` with `parameters` (may be nullptr: defaults) into
  /// `output` and, when given, a textured display copy into `display`. Returns true on success.
  /// On failure the outputs are untouched and GetErrorMessage() says what was wrong with which
  /// input.
  bool Parameterize(vtkTubularModelNode* input, vtkTubularParameterNode* parameters,
                    vtkTubularModelNode* output, vtkTubularModelNode* display = nullptr);

  /// The names of every setting above, separated by commas (for checking scripts' settings).
  static const char* GetParameterNames();

  /// Asks a run in progress (on another thread) to stop at its next progress report; the run
  /// then fails with a message that says it was cancelled and leaves its outputs untouched.
  void Cancel() { this->CancelRequested = true; }

  const char* GetErrorMessage() const { return this->ErrorMessage.c_str(); }
  /// A readable summary of the last successful run (topology, preparation, h, distortions).
  const char* GetReport() const { return this->Report.c_str(); }
  double GetProgress() const { return this->Progress; }
  const char* GetProgressText() const { return this->ProgressText.c_str(); }

  /// Results of the last successful run.
  vtkGetMacro(CylinderLength, double);
  vtkGetMacro(DistortionDirichlet, double);
  vtkGetMacro(DistortionStretch, double);
  vtkGetMacro(DistortionArea, double);
  vtkGetMacro(DistortionAngle, double);
  vtkGetMacro(NumberOfFlippedTriangles, int);
  vtkGetMacro(NumberOfDegenerateTriangles, int);
  vtkGetMacro(NumberOfFlippedEars, int);
  /// Whether the last run repaired its input, what it mended (and where), and how far the
  /// repaired surface lies from the input (mm).
  vtkGetMacro(Repaired, bool);
  const char* GetRepairDefect() const { return this->RepairDefect.c_str(); }
  const char* GetRepairSummary() const { return this->RepairSummary.c_str(); }
  vtkGetMacro(RepairMeanDistance, double);
  vtkGetMacro(RepairMaxDistance, double);

protected:
  vtkCylParamLogic() = default;
  ~vtkCylParamLogic() override = default;

private:
  void SetProgress(double fraction, const std::string& text);

  std::string ErrorMessage;
  std::atomic<bool> CancelRequested{false};
  std::string Report;
  std::string ProgressText;
  double Progress = 0.0;
  double CylinderLength = 0.0;
  double DistortionDirichlet = 0.0;
  double DistortionStretch = 0.0;
  double DistortionArea = 0.0;
  double DistortionAngle = 0.0;
  int NumberOfFlippedTriangles = 0;
  int NumberOfDegenerateTriangles = 0;
  int NumberOfFlippedEars = 0;
  bool Repaired = false;
  std::string RepairDefect;
  std::string RepairSummary;
  double RepairMeanDistance = 0.0;
  double RepairMaxDistance = 0.0;

  vtkCylParamLogic(const vtkCylParamLogic&) = delete;
  void operator=(const vtkCylParamLogic&) = delete;
};
