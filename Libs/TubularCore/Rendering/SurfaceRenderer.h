#pragma once

#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <array>
#include <string>
#include <vector>

namespace tubular
{

/// One value of an array shown as a category (a binary map: not significant / significant),
/// with its colour and its name in the legend.
struct ColourCategory
{
  double value = 0.0;
  std::string label;
  std::array<double, 3> colour = {0.8, 0.8, 0.8};
};

/// One panel of a rendered figure.
struct SurfacePanel
{
  vtkSmartPointer<vtkPolyData> surface;
  std::string title;
  /// Show the iso-parametric line texture (the surface needs texture coordinates; see
  /// texturedDisplayCopy()).
  bool isoLines = false;
  /// Colour by this cell array instead (empty: a plain surface).
  std::string cellArray;
  std::string colorBarTitle;
  /// The cell array holds RGB colours (3 unsigned chars): shown as they are, no colour bar.
  bool directColours = false;
  /// Colour range; [0, 0] takes the array's 1st to 99th percentile.
  std::array<double, 2> range = {0.0, 0.0};
  bool logScale = false;
  /// The array's values are categories: each drawn in its colour, the legend naming them
  /// (instead of a continuous colour bar).
  std::vector<ColourCategory> categories;
  /// A scale bar of this length (mm) under the surface (0: none).
  double scaleBar = 0.0;
  /// A line of small text under the title (the view's orientation, a caption).
  std::string subtitle;
};

/// Camera shared by the panels: it looks along `direction` at the centre of the surfaces'
/// common bounds, with `up` upwards. The default is an anterior view (RAS: looking from +A
/// towards -A, superior up), the radiological frontal view.
struct SurfaceCamera
{
  std::array<double, 3> direction = {0.0, -1.0, 0.0};
  std::array<double, 3> up = {0.0, 0.0, 1.0};
  double zoom = 1.0;
};

/// A copy of `surface` (its points and cells shared, its arrays dropped) whose cells carry
/// `colour` in the cell array "Colour", for a panel with `directColours`.
vtkSmartPointer<vtkPolyData> colouredCopy(vtkPolyData* surface,
                                          const std::array<unsigned char, 3>& colour);

/// Renders the panels side by side into a PNG of width x height pixels (offscreen; needs an X
/// display, e.g. xvfb-run). Writes to a temporary name and renames. Throws InvalidInputError
/// when the file cannot be written or a named array is missing.
void renderSurfacePanels(const std::vector<SurfacePanel>& panels, int width, int height,
                         const std::string& path, const SurfaceCamera& camera = {});

} // namespace tubular
