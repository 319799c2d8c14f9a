#pragma once

// Pieces shared by the renderers of this folder.

#include <vtkSmartPointer.h>

#include <array>
#include <string>

class vtkDataArray;
class vtkLookupTable;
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

/// A title centred at the top of the renderer's viewport, sized for a window `height` pixels
/// tall; dark for light backgrounds, or light.
void addPanelTitle(vtkRenderer* renderer, const std::string& text, int height, bool light = false);

/// Renders `window` and writes it as a PNG (atomically). Throws InvalidInputError on failure.
void writeWindowPng(vtkRenderWindow* window, const std::string& path);

} // namespace tubular::detail
