#pragma once

#include "Scene/vtkTubularNode.h"

#include <array>
#include <string>
#include <vector>

/// Control points in RAS millimetres with labels: a point list ("Fiducial") or a curve
/// ("Curve"), as Slicer's markups nodes. Saved as Slicer markups JSON (.mrk.json).
class vtkTubularMarkupsNode : public vtkTubularNode
{
public:
  static vtkTubularMarkupsNode* New();
  vtkTypeMacro(vtkTubularMarkupsNode, vtkTubularNode);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  const char* GetNodeTagName() override { return "Markups"; }

  /// "Fiducial", "Line", "Angle", "Curve", "ClosedCurve", "Plane" or "ROI".
  void SetMarkupType(const char* type);
  const char* GetMarkupType() const { return this->MarkupType.c_str(); }

  /// Appends a control point (RAS) and returns its index.
  int AddControlPoint(double r, double a, double s, const char* label = nullptr);
  int GetNumberOfControlPoints() const { return static_cast<int>(this->Points.size()); }
  void GetNthControlPointPosition(int n, double position[3]) const;
  const char* GetNthControlPointLabel(int n) const;
  void SetNthControlPointLabel(int n, const char* label);
  /// A free-text note per point (Slicer's control point "description").
  const char* GetNthControlPointDescription(int n) const;
  void SetNthControlPointDescription(int n, const char* description);
  void RemoveNthControlPoint(int n);
  void RemoveAllControlPoints();

protected:
  vtkTubularMarkupsNode() = default;
  ~vtkTubularMarkupsNode() override = default;

private:
  struct ControlPoint
  {
    std::array<double, 3> position;
    std::string label;
    std::string description;
  };
  std::string MarkupType = "Fiducial";
  std::vector<ControlPoint> Points;

  vtkTubularMarkupsNode(const vtkTubularMarkupsNode&) = delete;
  void operator=(const vtkTubularMarkupsNode&) = delete;
};
