#include "Rendering/SliceRenderer.h"

#include "Core/Errors.h"
#include "Rendering/RenderingSupport.h"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCutter.h>
#include <vtkExtractVOI.h>
#include <vtkImageActor.h>
#include <vtkImageMapToWindowLevelColors.h>
#include <vtkImageMapper3D.h>
#include <vtkNew.h>
#include <vtkPlane.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>

#include <cmath>

namespace tubular
{

namespace
{

struct Vector
{
  double x = 0, y = 0, z = 0;
  double dot(const Vector& o) const { return x * o.x + y * o.y + z * o.z; }
  double norm() const { return std::sqrt(dot(*this)); }
  Vector operator*(double s) const { return {x * s, y * s, z * s}; }
  Vector operator+(const Vector& o) const { return {x + o.x, y + o.y, z + o.z}; }
  Vector operator-(const Vector& o) const { return {x - o.x, y - o.y, z - o.z}; }
};

Vector column(vtkMatrix4x4* m, int c)
{
  return {m->GetElement(0, c), m->GetElement(1, c), m->GetElement(2, c)};
}

Vector transformPoint(vtkMatrix4x4* m, double i, double j, double k)
{
  const double p[4] = {i, j, k, 1.0};
  double q[4];
  m->MultiplyPoint(p, q);
  return {q[0], q[1], q[2]};
}

} // namespace

void renderSlicePanels(const std::vector<SlicePanel>& panels, int width, int height,
                       const std::string& path)
{
  if (panels.empty() || width < 16 || height < 16)
  {
    throw InvalidInputError("a figure needs at least one panel and a size of 16 pixels or more");
  }
  vtkSmartPointer<vtkRenderWindow> window = detail::newOffscreenWindow(width, height);
  const double panelWidth = 1.0 / static_cast<double>(panels.size());
  for (size_t p = 0; p < panels.size(); ++p)
  {
    const SlicePanel& panel = panels[p];
    if (!panel.image || !panel.ijkToRas || panel.axis < 0 || panel.axis > 2)
    {
      throw InvalidInputError("a slice panel needs an image, its placement and an axis 0, 1 or 2");
    }
    int dims[3];
    panel.image->GetDimensions(dims);
    const int a = panel.axis;
    const int index = panel.index < 0 ? dims[a] / 2 : panel.index;
    if (index >= dims[a])
    {
      throw InvalidInputError("slice " + std::to_string(index) + " is outside the image (" +
                              std::to_string(dims[a]) + " slices)");
    }
    int voi[6] = {0, dims[0] - 1, 0, dims[1] - 1, 0, dims[2] - 1};
    voi[2 * a] = voi[2 * a + 1] = index;
    vtkNew<vtkExtractVOI> slice;
    slice->SetInputData(panel.image);
    slice->SetVOI(voi);
    vtkNew<vtkImageMapToWindowLevelColors> grey;
    grey->SetInputConnection(slice->GetOutputPort());
    grey->SetWindow(panel.window);
    grey->SetLevel(panel.level);
    grey->SetOutputFormatToRGB();
    vtkNew<vtkImageActor> image;
    image->GetMapper()->SetInputConnection(grey->GetOutputPort());
    image->SetUserMatrix(panel.ijkToRas);
    image->SetDisplayExtent(voi); // else only the first slice along k of the extent is shown
    image->InterpolateOff();

    vtkNew<vtkRenderer> renderer;
    renderer->SetViewport(p * panelWidth, 0.0, (p + 1) * panelWidth, 1.0);
    renderer->SetBackground(0.0, 0.0, 0.0);
    renderer->AddViewProp(image);

    // The slice plane in RAS: through the slice's voxel centres, normal to the other two axes.
    const int u = (a + 1) % 3, v = (a + 2) % 3;
    double centreIndex[3] = {0.5 * (dims[0] - 1), 0.5 * (dims[1] - 1), 0.5 * (dims[2] - 1)};
    centreIndex[a] = index;
    const Vector centre =
        transformPoint(panel.ijkToRas, centreIndex[0], centreIndex[1], centreIndex[2]);
    const Vector du = column(panel.ijkToRas, u), dv = column(panel.ijkToRas, v);
    Vector normal = {du.y * dv.z - du.z * dv.y, du.z * dv.x - du.x * dv.z,
                     du.x * dv.y - du.y * dv.x};
    normal = normal * (1.0 / normal.norm());
    // Seen as a radiologist reads it: coronal slices from the front, axial ones from the feet,
    // sagittal ones from the patient's left.
    const double components[3] = {normal.x, normal.y, normal.z};
    int dominant = 0;
    for (int c = 1; c < 3; ++c)
    {
      if (std::abs(components[c]) > std::abs(components[dominant]))
      {
        dominant = c;
      }
    }
    if ((dominant == 1) != (components[dominant] > 0.0))
    {
      normal = normal * -1.0;
    }
    if (panel.outline && panel.outline->GetNumberOfPoints() > 0)
    {
      vtkNew<vtkPlane> plane;
      plane->SetOrigin(centre.x, centre.y, centre.z);
      plane->SetNormal(normal.x, normal.y, normal.z);
      vtkNew<vtkCutter> cutter;
      cutter->SetInputData(panel.outline);
      cutter->SetCutFunction(plane);
      vtkNew<vtkPolyDataMapper> mapper;
      mapper->SetInputConnection(cutter->GetOutputPort());
      mapper->ScalarVisibilityOff();
      vtkNew<vtkActor> lines;
      lines->SetMapper(mapper);
      lines->GetProperty()->SetColor(1.0, 0.25, 0.15);
      lines->GetProperty()->SetLineWidth(2.0);
      lines->GetProperty()->LightingOff();
      // Just in front of the slice so that it is not hidden by it.
      const double lift = 0.5 * std::min(du.norm(), dv.norm());
      lines->SetPosition(normal.x * lift, normal.y * lift, normal.z * lift);
      renderer->AddActor(lines);
    }
    if (!panel.title.empty())
    {
      detail::addPanelTitle(renderer, panel.title, height, true);
    }
    // Up: the in-plane axis closest to superior (anterior for axial slices).
    const auto along = [dominant](const Vector& d)
    { return (dominant == 2 ? d.y : d.z) / d.norm(); };
    const Vector up = std::abs(along(du)) > std::abs(along(dv)) ? du * (along(du) < 0 ? -1.0 : 1.0)
                                                                : dv * (along(dv) < 0 ? -1.0 : 1.0);
    const double halfU = 0.5 * (dims[u] - 1) * du.norm(), halfV = 0.5 * (dims[v] - 1) * dv.norm();
    const bool uIsUp = up.dot(du) != 0.0 && std::abs(up.dot(du)) > std::abs(up.dot(dv));
    const double halfHeight = uIsUp ? halfU : halfV, halfWidth = uIsUp ? halfV : halfU;
    const double aspect = panelWidth * width / height;
    const double scale = std::max(halfHeight, halfWidth / aspect) * 1.12;
    const Vector eye = centre + normal * (4.0 * (halfU + halfV) + 10.0);
    vtkCamera* camera = renderer->GetActiveCamera();
    camera->ParallelProjectionOn();
    camera->SetFocalPoint(centre.x, centre.y, centre.z);
    camera->SetPosition(eye.x, eye.y, eye.z);
    camera->SetViewUp(up.x, up.y, up.z);
    camera->SetParallelScale(scale);
    renderer->ResetCameraClippingRange();
    window->AddRenderer(renderer);
  }
  detail::writeWindowPng(window, path);
}

} // namespace tubular
