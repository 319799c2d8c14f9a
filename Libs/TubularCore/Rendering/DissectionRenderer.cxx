#include "Rendering/DissectionRenderer.h"

#include "Core/Errors.h"
#include "Rendering/RenderingSupport.h"
#include "Scene/ArrayNames.h"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataNormals.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>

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
    const double length = fieldValue(panel.flat, arrays::CylinderLength);
    const double scale = fieldValue(panel.flat, arrays::FlatScale);
    const FlatImageLayout layout = layoutFlatImage(length, panelWidth, panelHeight);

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
      renderer->AddViewProp(detail::colourByArray(
          panel.flat, mapper, actor, panel.overlay, panel.range, panel.logScale,
          panel.colorBarTitle.empty() ? panel.overlay : panel.colorBarTitle));
    }
    if (!panel.title.empty())
    {
      vtkNew<vtkTextActor> title;
      title->SetInput(panel.title.c_str());
      title->GetTextProperty()->SetColor(0.95, 0.95, 0.95);
      title->GetTextProperty()->SetFontSize(std::max(12, panelWidth / 18));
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
    const double centreX = (0.5 * panelWidth - layout.left) * unit;
    const double centreY = (0.5 * panelHeight - layout.bottom) * unit;
    camera->SetFocalPoint(centreX, centreY, 0.0);
    camera->SetPosition(centreX, centreY, 10.0 * (kTwoPi + length) * scale);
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
