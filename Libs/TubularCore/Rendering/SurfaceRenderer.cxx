#include "Rendering/SurfaceRenderer.h"

#include "Core/Errors.h"
#include "Rendering/ParameterizationDisplay.h"
#include "Rendering/RenderingSupport.h"

#include <Eigen/Geometry>
#include <vtkNew.h>

#include <vtkActor.h>
#include <vtkActor2D.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCoordinate.h>
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkLookupTable.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataMapper2D.h>
#include <vtkProperty.h>
#include <vtkProperty2D.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkTexture.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

namespace tubular
{

namespace
{

vtkSmartPointer<vtkActor> surfaceActor(const SurfacePanel& panel, vtkRenderer* renderer)
{
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(panel.surface);
  mapper->ScalarVisibilityOff();
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  vtkProperty* property = actor->GetProperty();
  property->SetInterpolationToPhong();
  property->SetAmbient(0.2);
  property->SetDiffuse(0.8);
  property->SetSpecular(0.15);
  property->SetSpecularPower(20.0);
  property->SetColor(0.93, 0.86, 0.78);
  if (panel.isoLines)
  {
    vtkNew<vtkTexture> texture;
    texture->SetInputData(isoLineTexture());
    texture->RepeatOn();
    texture->InterpolateOn();
    texture->MipmapOn();
    texture->SetMaximumAnisotropicFiltering(8.0f);
    actor->SetTexture(texture);
    property->SetColor(1.0, 1.0, 1.0);
  }
  else if (!panel.cellArray.empty())
  {
    vtkDataArray* values = panel.surface->GetCellData()->GetArray(panel.cellArray.c_str());
    if (!values)
    {
      throw InvalidInputError("the surface has no cell array '" + panel.cellArray + "' to show");
    }
    if (panel.directColours)
    {
      if (values->GetNumberOfComponents() != 3 || values->GetDataType() != VTK_UNSIGNED_CHAR)
      {
        throw InvalidInputError("the cell array '" + panel.cellArray +
                                "' is not RGB colours (3 unsigned chars)");
      }
      mapper->ScalarVisibilityOn();
      mapper->SetScalarModeToUseCellFieldData();
      mapper->SelectColorArray(panel.cellArray.c_str());
      mapper->SetColorModeToDirectScalars();
      return actor;
    }
    const std::string barTitle =
        panel.colorBarTitle.empty() ? panel.cellArray : panel.colorBarTitle;
    detail::ColourMapping colours;
    if (panel.categories.empty())
    {
      colours = detail::makeColourMapping(values, panel.range, panel.logScale, barTitle);
    }
    else
    {
      colours = detail::makeCategoryMapping(panel.categories, barTitle);
    }
    mapper->ScalarVisibilityOn();
    mapper->SetScalarModeToUseCellFieldData();
    mapper->SelectColorArray(panel.cellArray.c_str());
    mapper->SetLookupTable(colours.lookupTable);
    mapper->UseLookupTableScalarRangeOn();
    vtkScalarBarActor* bar = colours.bar;
    bar->SetPosition(0.15, 0.03);
    bar->SetWidth(0.7);
    renderer->AddViewProp(bar);
  }
  return actor;
}

} // namespace

void renderSurfacePanels(const std::vector<SurfacePanel>& panels, int width, int height,
                         const std::string& path, const SurfaceCamera& camera)
{
  if (panels.empty() || width < 16 || height < 16)
  {
    throw InvalidInputError("a figure needs at least one panel and a size of 16 pixels or more");
  }
  vtkSmartPointer<vtkRenderWindow> window = detail::newOffscreenWindow(width, height);
  window->SetMultiSamples(4);

  double bounds[6] = {1e300, -1e300, 1e300, -1e300, 1e300, -1e300};
  for (const SurfacePanel& panel : panels)
  {
    double b[6];
    panel.surface->GetBounds(b);
    for (int k = 0; k < 3; ++k)
    {
      bounds[2 * k] = std::min(bounds[2 * k], b[2 * k]);
      bounds[2 * k + 1] = std::max(bounds[2 * k + 1], b[2 * k + 1]);
    }
  }
  const Eigen::Vector3d centre(0.5 * (bounds[0] + bounds[1]), 0.5 * (bounds[2] + bounds[3]),
                               0.5 * (bounds[4] + bounds[5]));
  const Eigen::Vector3d direction =
      Eigen::Vector3d(camera.direction[0], camera.direction[1], camera.direction[2]).normalized();
  const Eigen::Vector3d right =
      direction.cross(Eigen::Vector3d(camera.up[0], camera.up[1], camera.up[2])).normalized();
  const Eigen::Vector3d up = right.cross(direction);
  // Half extents of the surfaces' points seen along the viewing direction (the points, not the
  // corners of their box: a bone seen obliquely would fill a fraction of its box's shadow).
  double halfWidth = 0.0, halfHeight = 0.0, depth = 0.0;
  for (const SurfacePanel& panel : panels)
  {
    for (vtkIdType k = 0; k < panel.surface->GetNumberOfPoints(); ++k)
    {
      double q[3];
      panel.surface->GetPoint(k, q);
      const Eigen::Vector3d p(q[0], q[1], q[2]);
      halfWidth = std::max(halfWidth, std::abs((p - centre).dot(right)));
      halfHeight = std::max(halfHeight, std::abs((p - centre).dot(up)));
      depth = std::max(depth, (p - centre).norm());
    }
  }
  const double panelWidth = 1.0 / static_cast<double>(panels.size());
  const bool anyBar = std::any_of(panels.begin(), panels.end(),
                                  [](const SurfacePanel& p) {
                                    return !p.cellArray.empty() && !p.isoLines && !p.directColours;
                                  });
  for (size_t i = 0; i < panels.size(); ++i)
  {
    const SurfacePanel& panel = panels[i];
    vtkNew<vtkRenderer> renderer;
    renderer->SetViewport(i * panelWidth, 0.0, (i + 1) * panelWidth, 1.0);
    renderer->SetBackground(1.0, 1.0, 1.0);
    renderer->AddActor(surfaceActor(panel, renderer));
    if (!panel.title.empty())
    {
      detail::addPanelTitle(renderer, panel.title, height);
    }
    if (!panel.subtitle.empty())
    {
      vtkNew<vtkTextActor> subtitle;
      subtitle->SetInput(panel.subtitle.c_str());
      subtitle->GetTextProperty()->SetColor(0.35, 0.35, 0.35);
      subtitle->GetTextProperty()->SetFontSize(std::max(10, height / 52));
      subtitle->GetTextProperty()->SetJustificationToCentered();
      subtitle->GetTextProperty()->SetVerticalJustificationToTop();
      subtitle->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
      subtitle->SetPosition(0.5, 0.925);
      renderer->AddViewProp(subtitle);
    }
    // Parallel projection framed on the surfaces, leaving room for the title and colour bar.
    const double top = panel.title.empty() ? 0.03 : 0.09;
    // The same frame in every panel (a colour bar in one leaves its room in all), so that the
    // surfaces stand side by side at one scale and height.
    const double bottom = anyBar ? 0.17 : 0.03;
    const double aspect = panelWidth * width / height;
    const double scale =
        std::max(halfHeight, halfWidth / aspect) / (1.0 - top - bottom) * 1.03 / camera.zoom;
    const Eigen::Vector3d focal = centre - up * scale * (bottom - top);
    const Eigen::Vector3d eye = focal - 3.0 * std::max(depth, 1e-6) * direction;
    vtkCamera* view = renderer->GetActiveCamera();
    view->ParallelProjectionOn();
    view->SetFocalPoint(focal.data());
    view->SetPosition(eye.data());
    view->SetViewUp(up.data());
    view->SetParallelScale(scale);
    renderer->ResetCameraClippingRange(bounds);
    if (panel.scaleBar > 0.0)
    {
      // A bar of scaleBar mm: the viewport is 2 * scale mm tall and 2 * scale * aspect wide.
      const double fraction = panel.scaleBar / (2.0 * scale * aspect);
      const double y = bottom + 0.02, x0 = 0.06;
      vtkNew<vtkPoints> points;
      points->InsertNextPoint(x0, y, 0.0);
      points->InsertNextPoint(x0 + fraction, y, 0.0);
      points->InsertNextPoint(x0, y - 0.012, 0.0);
      points->InsertNextPoint(x0, y + 0.012, 0.0);
      points->InsertNextPoint(x0 + fraction, y - 0.012, 0.0);
      points->InsertNextPoint(x0 + fraction, y + 0.012, 0.0);
      vtkNew<vtkCellArray> lines;
      for (const vtkIdType pair : {0, 2, 4})
      {
        const vtkIdType ids[2] = {pair, pair + 1};
        lines->InsertNextCell(2, ids);
      }
      vtkNew<vtkPolyData> line;
      line->SetPoints(points);
      line->SetLines(lines);
      vtkNew<vtkCoordinate> normalized;
      normalized->SetCoordinateSystemToNormalizedViewport();
      vtkNew<vtkPolyDataMapper2D> mapper;
      mapper->SetInputData(line);
      mapper->SetTransformCoordinate(normalized);
      vtkNew<vtkActor2D> bar;
      bar->SetMapper(mapper);
      bar->GetProperty()->SetColor(0.1, 0.1, 0.1);
      bar->GetProperty()->SetLineWidth(2.0);
      renderer->AddViewProp(bar);
      vtkNew<vtkTextActor> label;
      std::ostringstream text;
      text << panel.scaleBar << " mm";
      label->SetInput(text.str().c_str());
      label->GetTextProperty()->SetColor(0.1, 0.1, 0.1);
      label->GetTextProperty()->SetFontSize(std::max(10, height / 45));
      label->GetTextProperty()->SetJustificationToCentered();
      label->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
      label->SetPosition(x0 + 0.5 * fraction, y + 0.018);
      renderer->AddViewProp(label);
    }
    window->AddRenderer(renderer);
  }
  detail::writeWindowPng(window, path);
}

vtkSmartPointer<vtkPolyData> colouredCopy(vtkPolyData* surface,
                                          const std::array<unsigned char, 3>& colour)
{
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->ShallowCopy(surface);
  poly->GetPointData()->Initialize();
  poly->GetCellData()->Initialize();
  vtkNew<vtkUnsignedCharArray> rgb;
  rgb->SetName("Colour");
  rgb->SetNumberOfComponents(3);
  rgb->SetNumberOfTuples(poly->GetNumberOfCells());
  for (vtkIdType c = 0; c < poly->GetNumberOfCells(); ++c)
  {
    rgb->SetTypedTuple(c, colour.data());
  }
  poly->GetCellData()->AddArray(rgb);
  return poly;
}

} // namespace tubular
