#pragma once

// Pieces shared by the renderers of this folder.

#include "Rendering/SurfaceRenderer.h"

#include <vtkSmartPointer.h>

#include <array>
#include <string>
#include <vector>

class vtkActor;
class vtkDataArray;
class vtkPolyData;
class vtkPolyDataMapper;
class vtkLookupTable;
class vtkProperty;
class vtkRenderWindow;
class vtkRenderer;
class vtkScalarBarActor;

namespace tubular::detail
{

/// Blue-to-red colours for `values` over `range` ([0, 0]: the 1st to 99th percentile of the
/// positive values), optionally logarithmic, and a horizontal colour bar for them.
struct ColourMapping
{
  vtkSmartPointer<vtkLookupTable> lookupTable;
  vtkSmartPointer<vtkScalarBarActor> bar;
};
ColourMapping makeColourMapping(vtkDataArray* values, std::array<double, 2> range, bool logScale,
                                const std::string& title);

/// Each category's value in its colour, and a legend of swatches named by the labels with the
/// title under them.
ColourMapping makeCategoryMapping(const std::vector<ColourCategory>& categories,
                                  const std::string& title);

/// Colours `actor`, drawn by `mapper` from `surface`, by its cell (or else point) array `name`
/// through makeColourMapping(), the material's own colour set to white so that the lighting
/// still shades it. Returns the colour bar (light text, for dark backgrounds); nullptr when the
/// surface has no such array.
vtkSmartPointer<vtkScalarBarActor> colourByArray(vtkPolyData* surface, vtkPolyDataMapper* mapper,
                                                 vtkActor* actor, const std::string& name,
                                                 std::array<double, 2> range, bool logScale,
                                                 const std::string& title);

/// A title centred at the top of the renderer's viewport, sized for a window `height` pixels
/// tall; dark for light backgrounds, or light.
void addPanelTitle(vtkRenderer* renderer, const std::string& text, int height, bool light = false);

/// An offscreen render window of width x height pixels. Throws InvalidInputError when this
/// process cannot render (no display: see DisplayCheck.h) or the size is not one it can
/// render (1 to 16384 pixels a side, at most 64 megapixels).
vtkSmartPointer<vtkRenderWindow> newOffscreenWindow(int width, int height);

/// The colon wall's colour and material for the flat and endoscopic views.
void setTissueLook(vtkProperty* property);

/// Renders `window` and writes it as a PNG (atomically). Throws InvalidInputError on failure.
void writeWindowPng(vtkRenderWindow* window, const std::string& path);

} // namespace tubular::detail
