#include "Rendering/RenderingSupport.h"

#include "Core/Errors.h"
#include "IO/AtomicFile.h"
#include "Rendering/DisplayCheck.h"

#include <vtkActor.h>
#include <vtkCellData.h>
#include <vtkCoordinate.h>
#include <vtkDataArray.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>
#include <vtkVariant.h>
#include <vtkWindowToImageFilter.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace tubular::detail
{

namespace
{

std::array<double, 2> percentileRange(vtkDataArray* values)
{
  std::vector<double> sorted;
  sorted.reserve(static_cast<size_t>(values->GetNumberOfTuples()));
  for (vtkIdType i = 0; i < values->GetNumberOfTuples(); ++i)
  {
    const double v = values->GetComponent(i, 0);
    if (v > 0.0 && std::isfinite(v))
    {
      sorted.push_back(v);
    }
  }
  if (sorted.empty())
  {
    return {0.0, 1.0};
  }
  std::sort(sorted.begin(), sorted.end());
  const double low = sorted[sorted.size() / 100];
  const double high = sorted[std::min(sorted.size() - 1, sorted.size() * 99 / 100)];
  return {low, high > low ? high : low * 1.01 + 1e-9};
}

} // namespace

ColourMapping makeColourMapping(vtkDataArray* values, std::array<double, 2> range, bool logScale,
                                const std::string& title)
{
  if (!(range[1] > range[0]))
  {
    range = percentileRange(values);
  }
  ColourMapping mapping;
  mapping.lookupTable = vtkSmartPointer<vtkLookupTable>::New();
  vtkLookupTable* colours = mapping.lookupTable;
  colours->SetRange(range[0], range[1]);
  if (logScale && range[0] > 0.0)
  {
    colours->SetScaleToLog10();
  }
  colours->SetHueRange(0.667, 0.0); // blue (low) to red (high)
  colours->SetSaturationRange(0.85, 0.85);
  colours->SetValueRange(0.95, 0.95);
  colours->SetNumberOfTableValues(256);
  colours->SetBelowRangeColor(0.2, 0.3, 0.9, 1.0);
  colours->SetAboveRangeColor(0.7, 0.0, 0.0, 1.0);
  colours->UseAboveRangeColorOn();
  colours->Build();

  mapping.bar = vtkSmartPointer<vtkScalarBarActor>::New();
  vtkScalarBarActor* bar = mapping.bar;
  bar->SetLookupTable(colours);
  bar->SetTitle(title.c_str());
  bar->SetNumberOfLabels(5);
  bar->SetLabelFormat("%-#.3g");
  bar->SetOrientationToHorizontal();
  // The labels and the title under the bar: above it the title would lie over the labels.
  bar->SetTextPositionToPrecedeScalarBar();
  bar->SetPosition(0.1, 0.02);
  bar->SetWidth(0.8);
  bar->SetHeight(0.1);
  bar->UnconstrainedFontSizeOn();
  for (vtkTextProperty* text : {bar->GetTitleTextProperty(), bar->GetLabelTextProperty()})
  {
    text->SetColor(0.1, 0.1, 0.1);
    text->ShadowOff();
    text->ItalicOff();
  }
  bar->GetTitleTextProperty()->SetFontSize(16);
  bar->GetLabelTextProperty()->SetFontSize(14);
  return mapping;
}

ColourMapping makeCategoryMapping(const std::vector<ColourCategory>& categories,
                                  const std::string& title)
{
  ColourMapping mapping;
  mapping.lookupTable = vtkSmartPointer<vtkLookupTable>::New();
  vtkLookupTable* table = mapping.lookupTable;
  const int n = static_cast<int>(categories.size());
  table->SetNumberOfTableValues(std::max(1, n));
  for (int k = 0; k < n; ++k)
  {
    const std::array<double, 3>& c = categories[k].colour;
    table->SetTableValue(k, c[0], c[1], c[2], 1.0);
    table->SetAnnotation(vtkVariant(categories[k].value), categories[k].label);
  }
  table->IndexedLookupOn();
  mapping.bar = vtkSmartPointer<vtkScalarBarActor>::New();
  vtkScalarBarActor* bar = mapping.bar;
  bar->SetLookupTable(table);
  bar->SetTitle(title.c_str());
  bar->SetOrientationToHorizontal();
  bar->SetTextPositionToPrecedeScalarBar();
  bar->DrawTickLabelsOff();
  bar->DrawAnnotationsOn();
  bar->SetPosition(0.1, 0.02);
  bar->SetWidth(0.8);
  bar->SetHeight(0.1);
  bar->UnconstrainedFontSizeOn();
  for (vtkTextProperty* text :
       {bar->GetTitleTextProperty(), bar->GetLabelTextProperty(), bar->GetAnnotationTextProperty()})
  {
    text->SetColor(0.1, 0.1, 0.1);
    text->ShadowOff();
    text->ItalicOff();
  }
  bar->GetTitleTextProperty()->SetFontSize(16);
  bar->GetAnnotationTextProperty()->SetFontSize(14);
  return mapping;
}

vtkSmartPointer<vtkRenderWindow> newOffscreenWindow(int width, int height)
{
  constexpr long long kMaximumSide = 16384, kMaximumPixels = 64ll << 20;
  if (width < 1 || height < 1 || width > kMaximumSide || height > kMaximumSide ||
      static_cast<long long>(width) * height > kMaximumPixels)
  {
    throw InvalidInputError("an image of " + std::to_string(width) + " x " +
                            std::to_string(height) +
                            " pixels cannot be rendered (1 to 16384 pixels a side, at most 64 "
                            "megapixels)");
  }
  requireRendering();
  auto window = vtkSmartPointer<vtkRenderWindow>::New();
  window->SetOffScreenRendering(1);
  window->SetSize(width, height);
  return window;
}

void writeWindowPng(vtkRenderWindow* window, const std::string& path)
{
  window->Render();
  vtkNew<vtkWindowToImageFilter> capture;
  capture->SetInput(window);
  capture->ReadFrontBufferOff();
  capture->Update();
  vtkNew<vtkPNGWriter> writer;
  writer->WriteToMemoryOn();
  writer->SetInputConnection(capture->GetOutputPort());
  writer->Write();
  vtkUnsignedCharArray* png = writer->GetResult();
  if (writer->GetErrorCode() != 0 || !png || png->GetNumberOfValues() == 0)
  {
    throw InvalidInputError("'" + path + "': the figure could not be encoded");
  }
  writeFileAtomically(path, {std::string_view(reinterpret_cast<const char*>(png->GetPointer(0)),
                                              static_cast<size_t>(png->GetNumberOfValues()))});
}

void addPanelTitle(vtkRenderer* renderer, const std::string& text, int height, bool light)
{
  vtkNew<vtkTextActor> title;
  title->SetInput(text.c_str());
  const double grey = light ? 0.95 : 0.1;
  title->GetTextProperty()->SetColor(grey, grey, grey);
  title->GetTextProperty()->SetFontSize(std::max(12, height / 40));
  title->GetTextProperty()->SetJustificationToCentered();
  title->GetTextProperty()->SetVerticalJustificationToTop();
  title->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
  title->SetPosition(0.5, 0.97);
  renderer->AddViewProp(title);
}

void setTissueLook(vtkProperty* property)
{
  property->SetInterpolationToPhong();
  property->SetColor(0.90, 0.66, 0.58);
  property->SetAmbient(0.08);
  property->SetDiffuse(0.85);
  property->SetSpecular(0.25);
  property->SetSpecularPower(25.0);
}

vtkSmartPointer<vtkScalarBarActor> colourByArray(vtkPolyData* surface, vtkPolyDataMapper* mapper,
                                                 vtkActor* actor, const std::string& name,
                                                 std::array<double, 2> range, bool logScale,
                                                 const std::string& title)
{
  vtkDataArray* cells = surface->GetCellData()->GetArray(name.c_str());
  vtkDataArray* points = surface->GetPointData()->GetArray(name.c_str());
  if (!cells && !points)
  {
    return nullptr;
  }
  const ColourMapping colours = makeColourMapping(cells ? cells : points, range, logScale, title);
  mapper->ScalarVisibilityOn();
  if (cells)
  {
    mapper->SetScalarModeToUseCellFieldData();
  }
  else
  {
    mapper->SetScalarModeToUsePointFieldData();
  }
  mapper->SelectColorArray(name.c_str());
  mapper->SetLookupTable(colours.lookupTable);
  mapper->UseLookupTableScalarRangeOn();
  actor->GetProperty()->SetColor(1.0, 1.0, 1.0);
  colours.bar->SetBarRatio(0.3);
  colours.bar->GetLabelTextProperty()->SetColor(0.9, 0.9, 0.9);
  colours.bar->GetTitleTextProperty()->SetColor(0.9, 0.9, 0.9);
  return colours.bar;
}

} // namespace tubular::detail
