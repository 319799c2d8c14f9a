#include "Rendering/DissectionRenderer.h"

#include "Scene/FlatModel.h"

#include "Core/Errors.h"
#include "Rendering/RenderingSupport.h"
#include "Scene/ArrayNames.h"

#include <vtkActor.h>
#include <vtkActor2D.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCoordinate.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataMapper2D.h>
#include <vtkPolyDataNormals.h>
#include <vtkProperty.h>
#include <vtkProperty2D.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>

#include <algorithm>
#include <sstream>

namespace tubular
{

namespace
{

double fieldValue(vtkPolyData* model, const char* name)
{
  vtkDataArray* array = model->GetFieldData()->GetArray(name);
  if (!array || array->GetNumberOfTuples() < 1)
  {
    throw InvalidInputError(std::string("the model is not a flat model (no ") + name + ")");
  }
  return array->GetComponent(0, 0);
}

vtkSmartPointer<vtkTextActor> pixelText(const std::string& text, double x, double y, int size,
                                        int justify, bool top = false)
{
  auto actor = vtkSmartPointer<vtkTextActor>::New();
  actor->SetInput(text.c_str());
  vtkTextProperty* p = actor->GetTextProperty();
  p->SetColor(0.9, 0.9, 0.9);
  p->SetFontSize(size);
  p->ShadowOff();
  if (justify < 0)
  {
    p->SetJustificationToLeft();
  }
  else if (justify > 0)
  {
    p->SetJustificationToRight();
  }
  else
  {
    p->SetJustificationToCentered();
  }
  if (top)
  {
    p->SetVerticalJustificationToTop();
  }
  else
  {
    p->SetVerticalJustificationToCentered();
  }
  actor->GetPositionCoordinate()->SetCoordinateSystemToViewport();
  actor->SetPosition(x, y);
  return actor;
}

// Light 2D lines (pixels of the panel, from its bottom left).
void addLines(vtkRenderer* renderer, vtkPoints* points, vtkCellArray* lines)
{
  vtkNew<vtkPolyData> frame;
  frame->SetPoints(points);
  frame->SetLines(lines);
  vtkNew<vtkPolyDataMapper2D> mapper;
  mapper->SetInputData(frame);
  vtkNew<vtkActor2D> actor;
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(0.85, 0.85, 0.85);
  actor->GetProperty()->SetLineWidth(1.0);
  renderer->AddViewProp(actor);
}

// Ticks and labels around the rectangle of `layout` (pixels of the panel, from its bottom left).
void addFlatAxes(vtkRenderer* renderer, const FlatImageLayout& layout, double length,
                 const FlatPanel& panel, int panelWidth, int panelHeight)
{
  const double x0 = layout.left, y0 = layout.bottom;
  const double x1 = x0 + kTwoPi * layout.pixelsPerUnit, y1 = y0 + length * layout.pixelsPerUnit;
  const int font = std::max(11, std::min(panelWidth, panelHeight) / 36);
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> lines;
  const auto segment = [&](double ax, double ay, double bx, double by)
  {
    const vtkIdType a = points->InsertNextPoint(ax, ay, 0.0);
    const vtkIdType b = points->InsertNextPoint(bx, by, 0.0);
    const vtkIdType ids[2] = {a, b};
    lines->InsertNextCell(2, ids);
  };
  // The frame, angle ticks every quarter turn, axial ticks every tenth of the length.
  segment(x0, y0, x1, y0);
  segment(x1, y0, x1, y1);
  segment(x1, y1, x0, y1);
  segment(x0, y1, x0, y0);
  const char* angles[5] = {"0\n0\u00b0", "pi/2\n90\u00b0", "pi\n180\u00b0", "3pi/2\n270\u00b0",
                           "2pi\n360\u00b0"};
  for (int q = 0; q <= 4; ++q)
  {
    const double x = x0 + (x1 - x0) * q / 4.0;
    segment(x, y0, x, y0 - 6.0);
    renderer->AddViewProp(pixelText(angles[q], x, y0 - 10.0, font, 0, true));
  }
  for (int t = 0; t <= 10; ++t)
  {
    const double y = y0 + (y1 - y0) * t / 10.0;
    segment(x0, y, x0 - (t % 5 == 0 ? 8.0 : 4.0), y);
    if (t % 5 == 0)
    {
      std::ostringstream label;
      label << (t == 0 ? "0" : t == 5 ? "0.5" : "1");
      renderer->AddViewProp(pixelText(label.str(), x0 - 11.0, y, font, 1));
    }
  }
  addLines(renderer, points, lines);
  // Axis titles and the ends' names.
  // The angle's meaning on a line of its own: a narrow panel would cut it off beside the title.
  renderer->AddViewProp(pixelText("angle around the axis (rad)" +
                                      (panel.angleZero.empty() ? "" : "\n" + panel.angleZero),
                                  0.5 * (x0 + x1), y0 - 3.0 * font - 10.0, font, 0, true));
  vtkSmartPointer<vtkTextActor> axial = pixelText("axial position (fraction of the length)",
                                                  x0 - 3.2 * font, 0.5 * (y0 + y1), font, 0);
  axial->GetTextProperty()->SetOrientation(90.0);
  renderer->AddViewProp(axial);
  if (!panel.bottomEnd.empty())
  {
    // On the rectangle, over a dark box: the overlay under it may be light.
    vtkSmartPointer<vtkTextActor> end =
        pixelText(panel.bottomEnd, 0.5 * (x0 + x1), y0 + 0.5 * font + 6.0, font, 0);
    end->GetTextProperty()->SetBackgroundColor(0.1, 0.1, 0.12);
    end->GetTextProperty()->SetBackgroundOpacity(0.7);
    renderer->AddViewProp(end);
  }
  if (!panel.topEnd.empty())
  {
    renderer->AddViewProp(pixelText(panel.topEnd, 0.5 * (x0 + x1), y1 + 0.9 * font + 4.0, font, 0));
  }
}

// Each strip's frame and its segment's number above it, in colon order left to right (a flat
// view of several strips: the angle and axial ticks of one rectangle would not say which is
// which).
void addStripFrames(vtkRenderer* renderer, const FlatImageLayout& layout,
                    const std::vector<FlatStrip>& strips, int panelWidth, int panelHeight)
{
  const int font = std::max(11, std::min(panelWidth, panelHeight) / 36);
  const bool oneSegment =
      std::all_of(strips.begin(), strips.end(),
                  [&](const FlatStrip& s) { return s.segment == strips.front().segment; });
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> lines;
  for (const FlatStrip& strip : strips)
  {
    const Eigen::Vector2d low = strip.offset - layout.origin;
    const Eigen::Vector2d high = low + strip.scale * Eigen::Vector2d(kTwoPi, strip.to - strip.from);
    const double x0 = layout.left + low.x() * layout.pixelsPerUnit;
    const double x1 = layout.left + high.x() * layout.pixelsPerUnit;
    const double y0 = layout.bottom + low.y() * layout.pixelsPerUnit;
    const double y1 = layout.bottom + high.y() * layout.pixelsPerUnit;
    const vtkIdType corner[4] = {
        points->InsertNextPoint(x0, y0, 0.0), points->InsertNextPoint(x1, y0, 0.0),
        points->InsertNextPoint(x1, y1, 0.0), points->InsertNextPoint(x0, y1, 0.0)};
    for (int k = 0; k < 4; ++k)
    {
      const vtkIdType ids[2] = {corner[k], corner[(k + 1) % 4]};
      lines->InsertNextCell(2, ids);
    }
    renderer->AddViewProp(pixelText(stripLabel(strips, &strip - strips.data()), 0.5 * (x0 + x1),
                                    y1 + 0.9 * font + 4.0, font, 0));
  }
  addLines(renderer, points, lines);
  renderer->AddViewProp(pixelText(
      oneSegment ? "from the first end (bottom left) to the second (top right), strip after strip"
                 : "each segment from its first end (bottom); colon order from left to right",
      0.5 * panelWidth, layout.bottom - 1.5 * font, font, 0));
}

} // namespace

void renderFlatViews(const std::vector<FlatPanel>& panels, int panelWidth, int panelHeight,
                     const std::string& path)
{
  if (panels.empty() || panelWidth < 8 || panelHeight < 8)
  {
    throw InvalidInputError("a flat view needs at least one panel of 8 x 8 pixels or more");
  }
  const int count = static_cast<int>(panels.size());
  vtkSmartPointer<vtkRenderWindow> window =
      detail::newOffscreenWindow(panelWidth * count, panelHeight);
  window->SetMultiSamples(0); // exact pixels: the navigation maps pixels to the surface
  for (int i = 0; i < count; ++i)
  {
    const FlatPanel& panel = panels[i];
    const auto extent = flatExtent(panel.flat);
    const std::vector<FlatStrip> strips = readFlatStrips(panel.flat);
    const double length = extent[1].y() - extent[0].y();
    const double scale = fieldValue(panel.flat, arrays::FlatScale);
    // With axes, the rectangle lies inside margins for the tick labels, the title and the bar.
    const int marginLeft = panel.axes ? std::max(60, panelWidth / 7) : 0;
    const int marginRight = panel.axes ? std::max(20, panelWidth / 25) : 0;
    const int marginTop = panel.axes ? std::max(70, panelHeight / 9) : 0;
    const int marginBottom = panel.axes ? std::max(150, panelHeight / 4) : 0;
    FlatImageLayout layout = layoutFlatImage(extent, panelWidth - marginLeft - marginRight,
                                             panelHeight - marginTop - marginBottom);
    layout.left += marginLeft;
    layout.bottom += marginBottom;
    layout.width = panelWidth;
    layout.height = panelHeight;

    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputData(panel.flat);
    mapper->ScalarVisibilityOff();
    vtkNew<vtkActor> actor;
    actor->SetMapper(mapper);
    detail::setTissueLook(actor->GetProperty());
    vtkNew<vtkRenderer> renderer;
    renderer->SetViewport(static_cast<double>(i) / count, 0.0, static_cast<double>(i + 1) / count,
                          1.0);
    renderer->SetBackground(0.12, 0.12, 0.14);
    renderer->TwoSidedLightingOff(); // points seen from behind stay dark
    renderer->AddActor(actor);

    if (!panel.overlay.empty())
    {
      vtkDataArray* cells = panel.flat->GetCellData()->GetArray(panel.overlay.c_str());
      vtkDataArray* points = panel.flat->GetPointData()->GetArray(panel.overlay.c_str());
      if (!cells && !points)
      {
        throw InvalidInputError("the flat model has no cell or point array '" + panel.overlay +
                                "' to overlay");
      }
      const std::string barTitle =
          panel.colorBarTitle.empty() ? panel.overlay : panel.colorBarTitle;
      vtkSmartPointer<vtkScalarBarActor> bar;
      if (panel.categories.empty())
      {
        bar = detail::colourByArray(panel.flat, mapper, actor, panel.overlay, panel.range,
                                    panel.logScale, barTitle);
      }
      else
      {
        const detail::ColourMapping mapping =
            detail::makeCategoryMapping(panel.categories, barTitle);
        mapper->ScalarVisibilityOn();
        if (cells)
        {
          mapper->SetScalarModeToUseCellFieldData();
        }
        else
        {
          mapper->SetScalarModeToUsePointFieldData();
        }
        mapper->SelectColorArray(panel.overlay.c_str());
        mapper->SetLookupTable(mapping.lookupTable);
        mapper->UseLookupTableScalarRangeOn();
        actor->GetProperty()->SetColor(1.0, 1.0, 1.0);
        bar = mapping.bar;
        bar->SetBarRatio(0.3);
        for (vtkTextProperty* text :
             {bar->GetTitleTextProperty(), bar->GetAnnotationTextProperty()})
        {
          text->SetColor(0.9, 0.9, 0.9);
        }
      }
      if (panel.axes)
      {
        bar->SetPosition(0.08, 0.01);
        bar->SetWidth(0.84);
        bar->SetHeight(static_cast<double>(marginBottom) * 0.45 / panelHeight);
      }
      renderer->AddViewProp(bar);
    }
    if (panel.axes && strips.empty())
    {
      addFlatAxes(renderer, layout, length, panel, panelWidth, panelHeight);
    }
    else if (panel.axes)
    {
      addStripFrames(renderer, layout, strips, panelWidth, panelHeight);
    }
    if (!panel.title.empty())
    {
      vtkNew<vtkTextActor> title;
      title->SetInput(panel.title.c_str());
      title->GetTextProperty()->SetColor(0.95, 0.95, 0.95);
      title->GetTextProperty()->SetFontSize(
          std::max(12, panel.axes ? panelWidth / 26 : panelWidth / 18));
      title->GetTextProperty()->SetJustificationToCentered();
      title->GetTextProperty()->SetVerticalJustificationToTop();
      title->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
      title->SetPosition(0.5, 0.995);
      renderer->AddViewProp(title);
    }

    // World units are the flat model's; the view maps them to the layout's pixels exactly.
    const double unit = scale / layout.pixelsPerUnit;
    vtkCamera* camera = renderer->GetActiveCamera();
    camera->ParallelProjectionOn();
    const double centreX = scale * layout.origin.x() + (0.5 * panelWidth - layout.left) * unit;
    const double centreY = scale * layout.origin.y() + (0.5 * panelHeight - layout.bottom) * unit;
    camera->SetFocalPoint(centreX, centreY, 0.0);
    camera->SetPosition(centreX, centreY, 10.0 * (layout.size.x() + length) * scale);
    camera->SetViewUp(0.0, 1.0, 0.0);
    camera->SetParallelScale(0.5 * panelHeight * unit);
    renderer->ResetCameraClippingRange();
    window->AddRenderer(renderer);
  }
  detail::writeWindowPng(window, path);
}

void renderCameraView(vtkPolyData* surface, const CameraPose& pose, int width, int height,
                      const std::string& path)
{
  if (width < 8 || height < 8)
  {
    throw InvalidInputError("a camera view needs 8 x 8 pixels or more");
  }
  vtkNew<vtkPolyDataNormals> normals;
  normals->SetInputData(surface);
  normals->SplittingOff();
  normals->ConsistencyOff();
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputConnection(normals->GetOutputPort());
  mapper->ScalarVisibilityOff();
  vtkNew<vtkActor> actor;
  actor->SetMapper(mapper);
  detail::setTissueLook(actor->GetProperty());
  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(0.05, 0.05, 0.06);
  renderer->TwoSidedLightingOn();
  renderer->AddActor(actor);
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->SetPosition(pose.position.data());
  camera->SetFocalPoint(pose.focalPoint.data());
  camera->SetViewUp(pose.viewUp.data());
  camera->SetViewAngle(pose.viewAngle);
  renderer->ResetCameraClippingRange();
  const double distance = (pose.focalPoint - pose.position).norm();
  camera->SetClippingRange(std::max(1e-3, 0.01 * distance), 50.0 * std::max(distance, 1.0));
  vtkSmartPointer<vtkRenderWindow> window = detail::newOffscreenWindow(width, height);
  window->AddRenderer(renderer);
  detail::writeWindowPng(window, path);
}

} // namespace tubular
