#pragma once

#include "Rendering/SurfaceRenderer.h"
#include "Unfolding/FlatNavigation.h"

#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <array>
#include <string>
#include <vector>

namespace tubular
{

/// One flat view in a figure.
struct FlatPanel
{
  /// A flat model (see flatPolyData()).
  vtkSmartPointer<vtkPolyData> flat;
  std::string title;
  /// A cell or point array to colour the view by (empty: the shaded wall alone). The shading
  /// still modulates the colours.
  std::string overlay;
  std::string colorBarTitle;
  /// [0, 0]: the array's 1st to 99th percentile.
  std::array<double, 2> range = {0.0, 0.0};
  bool logScale = false;
  /// The overlay's values are categories (see SurfacePanel::categories).
  std::vector<ColourCategory> categories;
  /// Axes around the rectangle: the angle (radians and degrees) along the bottom, the axial
  /// position as a fraction of the length up the left side, and the names of the two ends and of
  /// the direction angle 0 faces. The rectangle then lies inside margins, not at
  /// layoutFlatImage(h, panelWidth, panelHeight).
  bool axes = false;
  std::string bottomEnd, topEnd; // e.g. "axial 0: distal end (inferior)"
  std::string angleZero;         // e.g. "angle 0 faces anterior"
};

/// Renders flat views side by side, each panel `panelWidth` x `panelHeight` pixels, in
/// parallel projection along -z with one headlight: the centreline-view shading of the flat
/// model's normals. Panel i shows its rectangle at layoutFlatImage(h, panelWidth, panelHeight),
/// shifted right by i panel widths. Needs an X display. Throws InvalidInputError for a model
/// that is not a flat model, a missing overlay array, or an unwritable file.
void renderFlatViews(const std::vector<FlatPanel>& panels, int panelWidth, int panelHeight,
                     const std::string& path);

/// Renders `surface` seen from a camera pose (perspective, headlight, both sides lit, since a
/// camera inside a lumen sees the back of outward-facing triangles).
void renderCameraView(vtkPolyData* surface, const CameraPose& pose, int width, int height,
                      const std::string& path);

} // namespace tubular
