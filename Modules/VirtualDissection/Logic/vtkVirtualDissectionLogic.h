#pragma once

#include <vtkObject.h>

#include <atomic>
#include <memory>
#include <string>
#include <vector>

class vtkPolyData;
class vtkTubularMarkupsNode;
class vtkTubularModelNode;
class vtkTubularParameterNode;

/// The logic of the VirtualDissection module: unfolds a colon to a flat, shaded dissection
/// view (§4.2) and links the flat view with the 3D surface. No GUI code.
///
/// Unfold() writes a flat model (see Scene/FlatModel.h) and the centreline as a Curve markups
/// node whose control points are sampled evenly in the axial coordinate, from the first end to
/// the second. The navigation (QueryPixel, QueryPoint) works on those two nodes; pixels count
/// from the top-left corner of a flat view of the given size; 3D answers are RAS millimetres.
class vtkVirtualDissectionLogic : public vtkObject
{
public:
  static vtkVirtualDissectionLogic* New();
  vtkTypeMacro(vtkVirtualDissectionLogic, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Settings on the parameter node.
  static constexpr const char* MethodParameter = "Method";           // stretch|conformal|haker|none
  static constexpr const char* MillimetresParameter = "Millimetres"; // true: flat model in mm
  /// true (default): a surface with handles or touching sheets is repaired before it is
  /// parameterized (Segmentation/SurfaceRepair.h); false refuses it.
  /// A surface of several segments (cell array Segment, a colon that collapsed in places): the
  /// one to take, 1, 2, ...; 0 (default) takes them all, each unfolded on its own and shown in
  /// its own strip, side by side in colon order (the strip table FlatStrips of the flat model,
  /// Scene/ArrayNames.h), each strip's first end the one facing the segment before it.
  static constexpr const char* SegmentParameter = "Segment";
  /// One segment shown in several strips side by side, of equal lengths, so that a long colon
  /// fills a landscape view: how many (1, default: one rectangle; 0: as many as fill a 16:10
  /// view best), and by how much neighbouring strips overlap (mm, default 15), so that a lesion
  /// on a strip's end is seen whole on the next.
  static constexpr const char* StripsParameter = "Strips";
  static constexpr const char* StripOverlapParameter = "StripOverlap";
  static constexpr const char* RepairParameter = "Repair";
  static constexpr const char* RepairVoxelSizeParameter = "RepairVoxelSize"; // mm, 0 = automatic
  /// A closed surface is opened at both ends when OpenEnds is true: at OpeningPoints (6 numbers,
  /// RAS) or the ends of its principal axis, with OpeningRadius (mm, 0 = automatic).
  static constexpr const char* OpenEndsParameter = "OpenEnds";
  static constexpr const char* OpeningPointsParameter = "OpeningPoints";
  static constexpr const char* OpeningRadiusParameter = "OpeningRadius";
  static constexpr const char* DefaultMethod = "stretch";
  void SetDefaultParameters(vtkTubularParameterNode* parameters);

  /// Unfolds the model of `input`. A model that carries cylindrical coordinates is unfolded as
  /// it is; otherwise it is parameterized first with the method on the parameter node, and
  /// refused when that method is "none". Writes the flat model into `flat`, the centreline into
  /// `centreline` and, when given, its polyline into `centrelineModel`. Returns true on
  /// success; on failure the outputs are untouched and GetErrorMessage() says why.
  bool Unfold(vtkTubularModelNode* input, vtkTubularParameterNode* parameters,
              vtkTubularModelNode* flat, vtkTubularMarkupsNode* centreline,
              vtkTubularModelNode* centrelineModel = nullptr);

  /// Renders the flat view of `flat` to a PNG of width x height pixels (a zero height or width
  /// follows the rectangle's aspect), coloured by the cell or point array `overlay` when it is
  /// not empty. Needs an X display.
  bool RenderFlatView(vtkTubularModelNode* flat, int width, int height, const char* overlay,
                      const char* path);

  /// Finds the surface point under pixel (x, y) of a width x height flat view, its centreline
  /// point and a camera looking at it from the centreline (or, where the centreline does not
  /// see it, from its inward normal). Results through the getters below.
  bool QueryPixel(vtkTubularModelNode* flat, vtkTubularMarkupsNode* centreline, int width,
                  int height, int x, int y);
  /// The pixel of a width x height flat view that shows the surface point nearest `point`
  /// (RAS); also sets the surface point, centreline point and camera for it.
  bool QueryPoint(vtkTubularModelNode* flat, vtkTubularMarkupsNode* centreline, int width,
                  int height, const double point[3]);
  /// The surface point at a point of the flat model's plane (in plane units, not scaled:
  /// (angle, axial) for a single rectangle, the laid-out position for strips), its centreline
  /// point and camera, as QueryPixel does for a pixel. Fails outside the rectangle or between
  /// strips.
  bool QueryParameter(vtkTubularModelNode* flat, vtkTubularMarkupsNode* centreline, double angle,
                      double axial);

  /// Renders the surface seen by the camera of the last query.
  bool RenderCameraView(vtkTubularModelNode* flat, int width, int height, const char* path);

  /// Results of the last query (RAS millimetres).
  void GetSurfacePoint(double point[3]) const;
  void GetCentrelinePoint(double point[3]) const;
  void GetCameraPosition(double point[3]) const;
  void GetCameraFocalPoint(double point[3]) const;
  void GetCameraViewUp(double direction[3]) const;
  bool GetCameraFallback() const;
  /// The camera's vertical view angle (degrees): a wide, endoluminal view.
  double GetCameraViewAngle() const;

  /// Coverage: marks the wall a camera sees (within 60 mm, in a view `viewAngle` degrees high
  /// and `aspect` times as wide, facing it, not hidden by a fold) as seen, and returns the share
  /// of the wall's area seen so far for the flat model last navigated (0 to 1); -1 before any.
  double MarkSeen(const double position[3], const double focalPoint[3], const double viewUp[3],
                  double viewAngle, double aspect);
  /// The share seen so far, and a new count from nothing.
  double GetCoverage() const;
  void ResetCoverage();
  void GetPixel(int pixel[2]) const;
  /// The flat plane point of the last query's surface point: (angle, axial) for a single
  /// rectangle, its laid-out position for strips (in the units QueryParameter takes).
  void GetParameter(double parameter[2]) const;
  /// The strip of the last query (0 for a single rectangle), the segment it shows (1, 2, ...),
  /// and (angle, axial) on that segment's own cylinder.
  int GetStrip() const;
  int GetSegment() const;
  void GetStripParameter(double parameter[2]) const;
  /// How much wall one unit of the flat plane (QueryParameter's units) stands for at the last
  /// query's spot: mm per unit, from the areas of the faces around it. The flat view is not to
  /// one scale: a dome's flat image is smaller than plain wall's (the map shrinks it).
  double GetLocalScale() const;
  /// The flat model's scale: its vertices are (angle, axial, 0) times this (1, or mm per unit).
  double GetFlatScale(vtkTubularModelNode* flat);

  /// Asks an Unfold in progress (on another thread) to stop at its next progress report; it
  /// then fails with a message that says it was cancelled and leaves its outputs untouched.
  void Cancel() { this->CancelRequested = true; }

  /// Results of the last Unfold: the cylinder length h (with several segments, the sum of theirs).
  vtkGetMacro(CylinderLength, double);
  /// The segments unfolded (1, or each of a collapsed colon's), each one's length along its
  /// centreline (mm) and the gaps between them (mm, from one's second end to the next's first),
  /// as comma-separated numbers.
  int GetSegmentCount() const { return static_cast<int>(this->SegmentLengths.size()); }
  std::string GetSegmentLengths() const;
  std::string GetSegmentGaps() const;
  /// Where the last Unfold's map cannot be read to scale: the fraction of the wall's area whose
  /// area distortion exceeds 2 (an area changed more than 3.7 times), and a warning saying how
  /// much, how bad and where along the colon ("" when under 1 % of the wall).
  vtkGetMacro(HighDistortionFraction, double);
  const char* GetDistortionWarning() const { return this->DistortionWarning.c_str(); }
  /// Whether the last Unfold repaired its input, what it mended (and where), and how far the
  /// repaired surface lies from the input (mm).
  vtkGetMacro(Repaired, bool);
  const char* GetRepairDefect() const { return this->RepairDefect.c_str(); }
  const char* GetRepairSummary() const { return this->RepairSummary.c_str(); }
  vtkGetMacro(RepairMeanDistance, double);
  vtkGetMacro(RepairMaxDistance, double);
  /// The names of every setting above, separated by commas (for checking scripts' settings).
  static const char* GetParameterNames();

  const char* GetErrorMessage() const { return this->ErrorMessage.c_str(); }
  const char* GetReport() const { return this->Report.c_str(); }
  const char* GetProgressText() const { return this->ProgressText.c_str(); }

protected:
  vtkVirtualDissectionLogic();
  ~vtkVirtualDissectionLogic() override;

private:
  struct Navigation;
  struct QueryResult;
  /// The navigator for a flat model and centreline, rebuilt when either changed.
  const Navigation* NavigationFor(vtkTubularModelNode* flat, vtkTubularMarkupsNode* centreline);
  void SetProgress(double fraction, const std::string& text);
  bool Fail(const std::string& message);

  std::unique_ptr<Navigation> Cache;
  std::unique_ptr<QueryResult> Query;
  std::string ErrorMessage;
  std::atomic<bool> CancelRequested{false};
  std::string Report;
  std::string ProgressText;
  double CylinderLength = 0.0;
  std::vector<double> SegmentLengths, SegmentGaps;
  double HighDistortionFraction = 0.0;
  std::string DistortionWarning;
  bool Repaired = false;
  std::string RepairDefect;
  std::string RepairSummary;
  double RepairMeanDistance = 0.0;
  double RepairMaxDistance = 0.0;

  vtkVirtualDissectionLogic(const vtkVirtualDissectionLogic&) = delete;
  void operator=(const vtkVirtualDissectionLogic&) = delete;
};
