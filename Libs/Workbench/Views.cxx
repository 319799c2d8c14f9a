#include "Views.h"

#include "Core/Errors.h"
#include "Rendering/RenderingSupport.h"
#include "Scene/ArrayNames.h"
#include "Scene/FlatModel.h"
#include "Scene/vtkTubularMarkupsNode.h"
#include "Scene/vtkTubularModelNode.h"
#include "Scene/vtkTubularScene.h"
#include "Scene/vtkTubularVolumeNode.h"

#include <Eigen/Geometry>
#include <QComboBox>
#include <QHBoxLayout>
#include <QKeyEvent>
#include <QLabel>
#include <QMouseEvent>
#include <QTimer>
#include <QVBoxLayout>
#include <QVTKOpenGLNativeWidget.h>
#include <QWheelEvent>

#include <vtkActor.h>
#include <vtkActor2D.h>
#include <vtkAppendPolyData.h>
#include <vtkBillboardTextActor3D.h>
#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellPicker.h>
#include <vtkDataArray.h>
#include <vtkDiskSource.h>
#include <vtkFieldData.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>
#include <vtkImageProperty.h>
#include <vtkImageResliceMapper.h>
#include <vtkImageSlice.h>
#include <vtkImageStack.h>
#include <vtkInteractorStyleImage.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkLookupTable.h>
#include <vtkMath.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataMapper2D.h>
#include <vtkPolyDataNormals.h>
#include <vtkProperty.h>
#include <vtkProperty2D.h>
#include <vtkQuadricClustering.h>
#include <vtkRenderWindow.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkSphereSource.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <vector>

namespace tubular::workbench
{

namespace display
{
bool visible(vtkTubularNode* node)
{
  const char* value = node ? node->GetAttribute(Visible) : nullptr;
  return !value || std::string(value) != "0";
}

std::array<double, 3> colour(vtkTubularNode* node)
{
  std::array<double, 3> rgb = {0.90, 0.73, 0.62};
  if (vtkTubularMarkupsNode::SafeDownCast(node))
  {
    rgb = {1.0, 0.5, 0.5}; // Slicer's markups colour
  }
  const char* value = node ? node->GetAttribute(Color) : nullptr;
  if (value)
  {
    std::istringstream in(value);
    std::array<double, 3> read{};
    char comma = 0;
    if (in >> read[0] >> comma >> read[1] >> comma >> read[2])
    {
      for (double& c : read)
      {
        c = std::clamp(c, 0.0, 1.0);
      }
      rgb = read;
    }
  }
  return rgb;
}

double opacity(vtkTubularNode* node)
{
  const char* value = node ? node->GetAttribute(Opacity) : nullptr;
  if (!value)
  {
    return 1.0;
  }
  char* end = nullptr;
  const double v = std::strtod(value, &end);
  return end != value && std::isfinite(v) ? std::clamp(v, 0.0, 1.0) : 1.0;
}

double millimetresPerFlatUnit(vtkPolyData* flat)
{
  // The mean areal scale: sqrt(surface area / flat area) over the whole model.
  vtkDataArray* surface = flat ? flat->GetPointData()->GetArray(arrays::SurfacePosition) : nullptr;
  vtkCellArray* polys = flat ? flat->GetPolys() : nullptr;
  if (!surface || !polys)
  {
    return 0.0;
  }
  double real = 0.0, plane = 0.0;
  vtkIdType count = 0;
  const vtkIdType* ids = nullptr;
  for (polys->InitTraversal(); polys->GetNextCell(count, ids);)
  {
    if (count != 3)
    {
      continue;
    }
    double p[3][3], q[3][3];
    for (int k = 0; k < 3; ++k)
    {
      surface->GetTuple(ids[k], p[k]);
      flat->GetPoint(ids[k], q[k]);
    }
    const Eigen::Vector3d a(p[0]), b(p[1]), c(p[2]);
    real += 0.5 * (b - a).cross(c - a).norm();
    plane += 0.5 * std::abs((q[1][0] - q[0][0]) * (q[2][1] - q[0][1]) -
                            (q[1][1] - q[0][1]) * (q[2][0] - q[0][0]));
  }
  return plane > 0.0 ? std::sqrt(real / plane) : 0.0;
}

bool isFlatModel(vtkTubularNode* node)
{
  auto* model = vtkTubularModelNode::SafeDownCast(node);
  return model && model->GetPolyData() &&
         model->GetPolyData()->GetPointData()->GetArray(arrays::SurfacePosition) &&
         model->GetPolyData()->GetFieldData()->GetArray(arrays::FlatScale);
}

bool isListed(vtkTubularNode* node)
{
  return node && std::string(node->GetNodeTagName()) != "Parameter";
}
} // namespace display

namespace
{
int devicePixels(QWidget* widget, int value)
{
  return static_cast<int>(std::lround(value * widget->devicePixelRatioF()));
}

void unlit(vtkActor* actor, const std::array<double, 3>& rgb)
{
  actor->GetProperty()->LightingOff();
  actor->GetProperty()->SetColor(rgb[0], rgb[1], rgb[2]);
}

// VTK's interactor styles act on keys of their own ("3" red-blue stereo, "w" wireframe, "e" and
// "q" quit the application, "f" fly to, ...). The viewer's views answer only the keys it
// documents (in their Qt event filters), so these styles ignore characters.
class QuietTrackballStyle : public vtkInteractorStyleTrackballCamera
{
public:
  static QuietTrackballStyle* New();
  vtkTypeMacro(QuietTrackballStyle, vtkInteractorStyleTrackballCamera);
  void OnChar() override {}
};
vtkStandardNewMacro(QuietTrackballStyle);

class QuietImageStyle : public vtkInteractorStyleImage
{
public:
  static QuietImageStyle* New();
  vtkTypeMacro(QuietImageStyle, vtkInteractorStyleImage);
  void OnChar() override {}
};
vtkStandardNewMacro(QuietImageStyle);

/// Left drag pans, the wheel and right drag zoom: an image viewer, no rotation.
class FlatInteractorStyle : public vtkInteractorStyleImage
{
public:
  static FlatInteractorStyle* New();
  vtkTypeMacro(FlatInteractorStyle, vtkInteractorStyleImage);
  void OnChar() override {}
  void OnLeftButtonDown() override
  {
    const int* p = this->Interactor->GetEventPosition();
    this->FindPokedRenderer(p[0], p[1]);
    if (this->CurrentRenderer)
    {
      this->GrabFocus(this->EventCallbackCommand);
      this->StartPan();
    }
  }
  void OnLeftButtonUp() override
  {
    if (this->State == VTKIS_PAN)
    {
      this->EndPan();
      if (this->Interactor)
      {
        this->ReleaseFocus();
      }
    }
  }
};
vtkStandardNewMacro(FlatInteractorStyle);

/// A proxy of about `target` triangles by quadric clustering (two passes to hit the size).
// A surface with point normals, so that the 3D view shades it smoothly (a virtual colonoscopy
// shows the wall, not its facets); the points are the surface's (no splitting), so that picks
// and markers keep their ids. A surface that carries its normals is shown as it is.
vtkSmartPointer<vtkPolyData> smoothShaded(vtkPolyData* surface)
{
  if (surface->GetPointData()->GetNormals() || surface->GetNumberOfPolys() == 0)
  {
    return surface;
  }
  vtkNew<vtkPolyDataNormals> normals;
  normals->SetInputData(surface);
  normals->SplittingOff();
  normals->ConsistencyOff();
  normals->ComputePointNormalsOn();
  normals->ComputeCellNormalsOff();
  normals->Update();
  return normals->GetOutput();
}

vtkSmartPointer<vtkPolyData> proxyOf(vtkPolyData* full, long long target)
{
  double b[6];
  full->GetBounds(b);
  const double extent[3] = {b[1] - b[0], b[3] - b[2], b[5] - b[4]};
  const double largest = std::max({extent[0], extent[1], extent[2], 1e-9});
  double divisions = 96.0;
  vtkSmartPointer<vtkPolyData> proxy;
  for (int pass = 0; pass < 2; ++pass)
  {
    vtkNew<vtkQuadricClustering> clustering;
    clustering->SetInputData(full);
    int n[3];
    for (int k = 0; k < 3; ++k)
    {
      n[k] = std::max(2, static_cast<int>(std::lround(divisions * extent[k] / largest)));
    }
    clustering->SetNumberOfDivisions(n);
    clustering->AutoAdjustNumberOfDivisionsOff();
    clustering->Update();
    proxy = clustering->GetOutput();
    const double got = std::max<double>(1.0, proxy->GetNumberOfPolys());
    divisions *= std::sqrt(static_cast<double>(target) / got);
  }
  return proxy;
}

vtkSmartPointer<vtkLookupTable> labelColours()
{
  vtkNew<vtkLookupTable> table;
  table->SetNumberOfTableValues(256);
  table->SetTableRange(0, 255);
  table->SetTableValue(0, 0, 0, 0, 0);
  const double palette[8][3] = {{0.50, 0.68, 0.50}, {0.95, 0.36, 0.30}, {0.35, 0.55, 0.90},
                                {0.93, 0.82, 0.30}, {0.70, 0.40, 0.80}, {0.30, 0.80, 0.80},
                                {0.95, 0.60, 0.20}, {0.85, 0.85, 0.85}};
  for (int i = 1; i < 256; ++i)
  {
    const double* c = palette[(i - 1) % 8];
    table->SetTableValue(i, c[0], c[1], c[2], 1.0);
  }
  table->Build();
  return table;
}
} // namespace

// ---------------------------------------------------------------------------------------------
// RenderView

struct RenderView::Pipeline
{
  vtkNew<vtkGenericOpenGLRenderWindow> window;
  vtkNew<vtkRenderer> renderer;
};

RenderView::RenderView(const QString& name, const QString& title, const QColor& colour,
                       QWidget* parent)
    : QWidget(parent), name_(name), pipeline_(std::make_unique<Pipeline>())
{
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->setSpacing(0);
  auto* bar = new QWidget(this);
  bar->setAutoFillBackground(true);
  QPalette palette = bar->palette();
  palette.setColor(QPalette::Window, colour);
  palette.setColor(QPalette::WindowText, colour.lightness() > 140 ? Qt::black : Qt::white);
  bar->setPalette(palette);
  headerLayout_ = new QHBoxLayout(bar);
  headerLayout_->setContentsMargins(4, 1, 4, 1);
  header_ = new QLabel(title, bar);
  header_->setPalette(palette);
  headerLayout_->addWidget(header_);
  headerLayout_->addStretch(1);
  layout->addWidget(bar);

  widget_ = new QVTKOpenGLNativeWidget(this);
  widget_->setObjectName(name + "View");
  widget_->setRenderWindow(pipeline_->window);
  pipeline_->window->AddRenderer(pipeline_->renderer);
  widget_->installEventFilter(this);
  widget_->setFocusPolicy(Qt::StrongFocus);
  layout->addWidget(widget_, 1);
}

RenderView::~RenderView() = default;

vtkRenderer* RenderView::renderer() const
{
  return pipeline_->renderer;
}
vtkRenderWindow* RenderView::renderWindow() const
{
  return pipeline_->window;
}
vtkCamera* RenderView::camera() const
{
  return pipeline_->renderer->GetActiveCamera();
}

void RenderView::setHeaderText(const QString& text)
{
  header_->setText(text);
}

void RenderView::render()
{
  if (widget_->isVisible())
  {
    pipeline_->window->Render();
  }
}

bool RenderView::pixelOfWorld(const double world[3], int pixel[2]) const
{
  vtkRenderer* r = pipeline_->renderer;
  r->SetWorldPoint(world[0], world[1], world[2], 1.0);
  r->WorldToDisplay();
  double display[3];
  r->GetDisplayPoint(display);
  const double ratio = widget_->devicePixelRatioF();
  const int height = devicePixels(widget_, widget_->height());
  pixel[0] = static_cast<int>(std::floor(display[0] / ratio));
  pixel[1] = static_cast<int>(std::floor((height - 1 - display[1]) / ratio + 0.5));
  return display[2] >= 0.0 && display[2] <= 1.0 && pixel[0] >= 0 && pixel[1] >= 0 &&
         pixel[0] < widget_->width() && pixel[1] < widget_->height();
}

void RenderView::worldOfPixel(int x, int y, double world[3]) const
{
  vtkRenderer* r = pipeline_->renderer;
  double focal[3];
  this->camera()->GetFocalPoint(focal);
  r->SetWorldPoint(focal[0], focal[1], focal[2], 1.0);
  r->WorldToDisplay();
  double display[3];
  r->GetDisplayPoint(display);
  const int height = devicePixels(widget_, widget_->height());
  r->SetDisplayPoint(devicePixels(widget_, x), height - 1 - devicePixels(widget_, y), display[2]);
  r->DisplayToWorld();
  double w[4];
  r->GetWorldPoint(w);
  for (int k = 0; k < 3; ++k)
  {
    world[k] = w[3] != 0.0 ? w[k] / w[3] : w[k];
  }
}

bool RenderView::eventFilter(QObject* watched, QEvent* event)
{
  if (watched == widget_)
  {
    if (event->type() == QEvent::MouseButtonPress)
    {
      auto* mouse = static_cast<QMouseEvent*>(event);
      pressing_ = mouse->button() == Qt::LeftButton;
      pressed_ = mouse->pos();
    }
    else if (event->type() == QEvent::KeyPress &&
             (static_cast<QKeyEvent*>(event)->key() == Qt::Key_N ||
              static_cast<QKeyEvent*>(event)->key() == Qt::Key_P) &&
             static_cast<QKeyEvent*>(event)->modifiers() == Qt::NoModifier)
    {
      emit findingStepRequested(static_cast<QKeyEvent*>(event)->key() == Qt::Key_N ? 1 : -1);
      return true;
    }
    else if (event->type() == QEvent::KeyPress && qobject_cast<ThreeDView*>(this) &&
             (static_cast<QKeyEvent*>(event)->key() == Qt::Key_Up ||
              static_cast<QKeyEvent*>(event)->key() == Qt::Key_Down) &&
             (static_cast<QKeyEvent*>(event)->modifiers() & ~Qt::ShiftModifier &
              ~Qt::KeypadModifier) == Qt::NoModifier)
    {
      auto* key = static_cast<QKeyEvent*>(event);
      const double step = (key->modifiers() & Qt::ShiftModifier) ? 20.0 : 5.0;
      emit flyRequested(key->key() == Qt::Key_Up ? step : -step);
      return true;
    }
    else if (event->type() == QEvent::MouseButtonDblClick &&
             static_cast<QMouseEvent*>(event)->button() == Qt::LeftButton)
    {
      QTimer::singleShot(0, this, [this] { emit doubleClicked(); });
    }
    else if (event->type() == QEvent::MouseButtonRelease)
    {
      auto* mouse = static_cast<QMouseEvent*>(event);
      if (pressing_ && mouse->button() == Qt::LeftButton &&
          (mouse->pos() - pressed_).manhattanLength() <= 3)
      {
        pressing_ = false;
        const QPoint at = mouse->pos();
        // After VTK has seen the release (its interaction ends first).
        QTimer::singleShot(0, this, [this, at] { emit clicked(at.x(), at.y()); });
      }
      pressing_ = false;
    }
  }
  return QWidget::eventFilter(watched, event);
}

// ---------------------------------------------------------------------------------------------
// SliceView

struct SliceView::Slices
{
  vtkNew<vtkImageStack> stack;
  vtkNew<vtkImageSlice> background;
  vtkNew<vtkImageResliceMapper> backgroundMapper;
  vtkNew<vtkImageSlice> labels;
  vtkNew<vtkImageResliceMapper> labelMapper;
  vtkNew<vtkActor> horizontal;
  vtkNew<vtkActor> vertical;
  vtkNew<vtkPolyData> horizontalLine;
  vtkNew<vtkPolyData> verticalLine;
  vtkTubularVolumeNode* backgroundNode = nullptr;
  vtkTubularVolumeNode* labelNode = nullptr;
  vtkMTimeType backgroundTime = 0;
  vtkMTimeType labelTime = 0;
  double crosshair[3] = {0, 0, 0};
  double spacing = 1.0;
  std::array<double, 3> normal{0, 0, 1};
  std::array<double, 3> up{0, 1, 0};
  bool haveVolume = false;
  bool crosshairPlaced = false;
  /// The patient directions at the view's left, right, top and bottom edges.
  std::array<vtkNew<vtkTextActor>, 4> letters;
};

SliceView::SliceView(const QString& name, Orientation orientation, QWidget* parent)
    : RenderView(name,
                 name.left(1) + "  " +
                     (orientation == Orientation::Axial      ? QStringLiteral("Axial")
                      : orientation == Orientation::Sagittal ? QStringLiteral("Sagittal")
                                                             : QStringLiteral("Coronal")),
                 orientation == Orientation::Axial      ? QColor(0xF3, 0x4A, 0x33)
                 : orientation == Orientation::Sagittal ? QColor(0xED, 0xD5, 0x4C)
                                                        : QColor(0x6E, 0xB0, 0x4B),
                 parent),
      orientation_(orientation), slices_(std::make_unique<Slices>())
{
  Slices& s = *slices_;
  if (orientation == Orientation::Axial)
  {
    s.normal = {0, 0, 1}; // seen from below: patient left on screen right, anterior up
    s.up = {0, 1, 0};
  }
  else if (orientation == Orientation::Sagittal)
  {
    s.normal = {1, 0, 0}; // seen from the left: anterior on screen left
    s.up = {0, 0, 1};
  }
  else
  {
    s.normal = {0, -1, 0}; // seen from the front: patient left on screen right
    s.up = {0, 0, 1};
  }
  for (vtkImageResliceMapper* mapper : {s.backgroundMapper.Get(), s.labelMapper.Get()})
  {
    mapper->SliceFacesCameraOn();
    mapper->SliceAtFocalPointOn();
  }
  s.background->SetMapper(s.backgroundMapper);
  s.labels->SetMapper(s.labelMapper);
  s.background->GetProperty()->SetInterpolationTypeToLinear();
  s.labels->GetProperty()->SetInterpolationTypeToNearest();
  s.labels->GetProperty()->SetLookupTable(labelColours());
  s.labels->GetProperty()->UseLookupTableScalarRangeOn();
  s.labels->GetProperty()->SetOpacity(0.5);
  s.labels->GetProperty()->SetLayerNumber(1);
  s.stack->AddImage(s.background);
  s.stack->AddImage(s.labels);
  s.stack->SetActiveLayer(0);
  s.stack->VisibilityOff();
  renderer()->AddViewProp(s.stack);
  renderer()->SetBackground(0, 0, 0);
  for (auto [actor, line] : {std::pair{s.horizontal.Get(), s.horizontalLine.Get()},
                             std::pair{s.vertical.Get(), s.verticalLine.Get()}})
  {
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputData(line);
    actor->SetMapper(mapper);
    unlit(actor, {1.0, 0.85, 0.2});
    actor->PickableOff();
    actor->VisibilityOff();
    renderer()->AddActor(actor);
  }
  camera()->ParallelProjectionOn();
  const double origin[3] = {0, 0, 0};
  placeCamera(origin);

  // Orientation letters, as PACS show them: the camera looks along the normal with `up` up, so
  // the screen's right is normal x up (for the axial view the patient's left: radiological).
  {
    const std::array<double, 3>& d = s.normal;
    const std::array<double, 3>& u = s.up;
    const std::array<double, 3> right = {d[1] * u[2] - d[2] * u[1], d[2] * u[0] - d[0] * u[2],
                                         d[0] * u[1] - d[1] * u[0]};
    const auto letter = [](const std::array<double, 3>& v, double sign)
    {
      int axis = 0;
      for (int a = 1; a < 3; ++a)
      {
        if (std::abs(v[a]) > std::abs(v[axis]))
        {
          axis = a;
        }
      }
      const bool positive = sign * v[axis] > 0.0;
      static const char* names[3][2] = {{"L", "R"}, {"P", "A"}, {"I", "S"}};
      return names[axis][positive ? 1 : 0];
    };
    const char* text[4] = {letter(right, -1.0), letter(right, 1.0), letter(u, 1.0),
                           letter(u, -1.0)};
    const double at[4][2] = {{0.012, 0.5}, {0.988, 0.5}, {0.5, 0.985}, {0.5, 0.015}};
    const int horizontal[4] = {VTK_TEXT_LEFT, VTK_TEXT_RIGHT, VTK_TEXT_CENTERED, VTK_TEXT_CENTERED};
    const int vertical[4] = {VTK_TEXT_CENTERED, VTK_TEXT_CENTERED, VTK_TEXT_TOP, VTK_TEXT_BOTTOM};
    for (int e = 0; e < 4; ++e)
    {
      vtkTextActor* actor = s.letters[e];
      actor->SetInput(text[e]);
      actor->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
      actor->SetPosition(at[e][0], at[e][1]);
      vtkTextProperty* property = actor->GetTextProperty();
      property->SetFontSize(15);
      property->BoldOn();
      property->SetColor(0.85, 0.95, 1.0);
      property->SetJustification(horizontal[e]);
      property->SetVerticalJustification(vertical[e]);
      actor->PickableOff();
      renderer()->AddActor2D(actor);
    }
  }

  vtkNew<QuietImageStyle> style;
  style->SetInteractionModeToImage2D();
  vtkWidget()->interactor()->SetInteractorStyle(style);
  vtkWidget()->installEventFilter(this);
}

SliceView::~SliceView() = default;

void SliceView::placeCamera(const double focal[3])
{
  const Slices& s = *slices_;
  vtkCamera* c = camera();
  c->SetFocalPoint(focal[0], focal[1], focal[2]);
  const double distance = 1000.0;
  c->SetPosition(focal[0] - distance * s.normal[0], focal[1] - distance * s.normal[1],
                 focal[2] - distance * s.normal[2]);
  c->SetViewUp(s.up[0], s.up[1], s.up[2]);
  c->SetClippingRange(distance - 500.0, distance + 500.0);
}

void SliceView::setVolumes(vtkTubularVolumeNode* background, vtkTubularVolumeNode* labels)
{
  Slices& s = *slices_;
  const auto place =
      [](vtkImageSlice* slice, vtkImageResliceMapper* mapper, vtkTubularVolumeNode* node)
  {
    mapper->SetInputData(node->GetImageData());
    vtkNew<vtkMatrix4x4> matrix;
    node->GetIJKToRASMatrix(matrix);
    slice->SetUserMatrix(matrix);
  };
  const bool newBackground = background != s.backgroundNode;
  if (background && (newBackground || background->GetMTime() != s.backgroundTime))
  {
    place(s.background, s.backgroundMapper, background);
    if (newBackground)
    {
      double range[2];
      background->GetImageData()->GetScalarRange(range);
      if (range[0] < -500.0 && range[1] > 300.0)
      {
        setWindowLevel(350.0, 40.0); // CT-Abdomen
      }
      else
      {
        setWindowLevel(std::max(1e-6, range[1] - range[0]), 0.5 * (range[0] + range[1]));
      }
    }
  }
  s.background->SetVisibility(background != nullptr);
  if (labels && (labels != s.labelNode || labels->GetMTime() != s.labelTime))
  {
    place(s.labels, s.labelMapper, labels);
  }
  s.labels->SetVisibility(labels != nullptr);
  s.stack->SetVisibility(background || labels);
  s.backgroundNode = background;
  s.labelNode = labels;
  s.backgroundTime = background ? background->GetMTime() : 0;
  s.labelTime = labels ? labels->GetMTime() : 0;
  const bool had = s.haveVolume;
  s.haveVolume = background || labels;
  if (s.haveVolume && (!had || newBackground))
  {
    resetView();
  }
  updateCrosshairActors();
}

void SliceView::setWindowLevel(double window, double level)
{
  slices_->background->GetProperty()->SetColorWindow(window);
  slices_->background->GetProperty()->SetColorLevel(level);
  render();
}

void SliceView::resetView()
{
  Slices& s = *slices_;
  vtkTubularVolumeNode* node = s.backgroundNode ? s.backgroundNode : s.labelNode;
  if (!node)
  {
    return;
  }
  double bounds[6];
  s.stack->GetBounds(bounds);
  const double centre[3] = {0.5 * (bounds[0] + bounds[1]), 0.5 * (bounds[2] + bounds[3]),
                            0.5 * (bounds[4] + bounds[5])};
  vtkNew<vtkMatrix4x4> matrix;
  node->GetIJKToRASMatrix(matrix);
  double spacing = 1e9;
  for (int c = 0; c < 3; ++c)
  {
    const double length = std::sqrt(matrix->GetElement(0, c) * matrix->GetElement(0, c) +
                                    matrix->GetElement(1, c) * matrix->GetElement(1, c) +
                                    matrix->GetElement(2, c) * matrix->GetElement(2, c));
    spacing = std::min(spacing, length);
  }
  s.spacing = spacing > 0 && spacing < 1e9 ? spacing : 1.0;
  // Fit the volume in the view; the slice stays at the crosshair once one was placed.
  if (!s.crosshairPlaced)
  {
    std::copy(centre, centre + 3, s.crosshair);
  }
  double focal[3] = {centre[0], centre[1], centre[2]};
  double along = 0.0;
  for (int k = 0; k < 3; ++k)
  {
    along += (s.crosshair[k] - centre[k]) * s.normal[k];
  }
  for (int k = 0; k < 3; ++k)
  {
    focal[k] += along * s.normal[k];
  }
  placeCamera(focal);
  // Fit the in-plane extent.
  double halfHeight = 0.0, halfWidth = 0.0;
  const double extent[3] = {bounds[1] - bounds[0], bounds[3] - bounds[2], bounds[5] - bounds[4]};
  double right[3] = {s.normal[1] * s.up[2] - s.normal[2] * s.up[1],
                     s.normal[2] * s.up[0] - s.normal[0] * s.up[2],
                     s.normal[0] * s.up[1] - s.normal[1] * s.up[0]};
  for (int k = 0; k < 3; ++k)
  {
    halfHeight += 0.5 * std::abs(s.up[k]) * extent[k];
    halfWidth += 0.5 * std::abs(right[k]) * extent[k];
  }
  const double aspect =
      vtkWidget()->height() > 0 ? double(vtkWidget()->width()) / vtkWidget()->height() : 1.0;
  camera()->SetParallelScale(1.05 * std::max(halfHeight, halfWidth / std::max(aspect, 1e-3)));
  updateCrosshairActors();
  render();
}

void SliceView::setCrosshair(const double ras[3])
{
  Slices& s = *slices_;
  std::copy(ras, ras + 3, s.crosshair);
  s.crosshairPlaced = true;
  double focal[3];
  camera()->GetFocalPoint(focal);
  double along = 0.0;
  for (int k = 0; k < 3; ++k)
  {
    along += (ras[k] - focal[k]) * s.normal[k];
  }
  for (int k = 0; k < 3; ++k)
  {
    focal[k] += along * s.normal[k];
  }
  placeCamera(focal);
  updateCrosshairActors();
  render();
}

void SliceView::centreOn(const double ras[3], double field)
{
  Slices& s = *slices_;
  if (!s.haveVolume)
  {
    return;
  }
  std::copy(ras, ras + 3, s.crosshair);
  s.crosshairPlaced = true;
  placeCamera(ras);
  camera()->SetParallelScale(0.5 * field);
  updateCrosshairActors();
  render();
}

void SliceView::step(int steps)
{
  Slices& s = *slices_;
  double focal[3];
  camera()->GetFocalPoint(focal);
  for (int k = 0; k < 3; ++k)
  {
    focal[k] += steps * s.spacing * s.normal[k];
    s.crosshair[k] += steps * s.spacing * s.normal[k];
  }
  placeCamera(focal);
  updateCrosshairActors();
  render();
}

void SliceView::updateCrosshairActors()
{
  Slices& s = *slices_;
  double focal[3];
  camera()->GetFocalPoint(focal);
  double offset = 0.0;
  for (int k = 0; k < 3; ++k)
  {
    offset += focal[k] * s.normal[k];
  }
  const double right[3] = {s.normal[1] * s.up[2] - s.normal[2] * s.up[1],
                           s.normal[2] * s.up[0] - s.normal[0] * s.up[2],
                           s.normal[0] * s.up[1] - s.normal[1] * s.up[0]};
  // The crosshair drawn on the slice plane, a little towards the camera.
  double c[3];
  double along = 0.0;
  for (int k = 0; k < 3; ++k)
  {
    along += (s.crosshair[k] - focal[k]) * s.normal[k];
  }
  for (int k = 0; k < 3; ++k)
  {
    c[k] = s.crosshair[k] - (along + 0.5) * s.normal[k];
  }
  const double half = 5000.0;
  const auto line = [&](vtkPolyData* poly, const double* direction)
  {
    vtkNew<vtkPoints> points;
    points->InsertNextPoint(c[0] - half * direction[0], c[1] - half * direction[1],
                            c[2] - half * direction[2]);
    points->InsertNextPoint(c[0] + half * direction[0], c[1] + half * direction[1],
                            c[2] + half * direction[2]);
    vtkNew<vtkCellArray> lines;
    const vtkIdType ids[2] = {0, 1};
    lines->InsertNextCell(2, ids);
    poly->SetPoints(points);
    poly->SetLines(lines);
  };
  line(s.horizontalLine, right);
  const double up[3] = {s.up[0], s.up[1], s.up[2]};
  line(s.verticalLine, up);
  s.horizontal->SetVisibility(s.haveVolume);
  s.vertical->SetVisibility(s.haveVolume);
  const char axis = orientation_ == Orientation::Axial      ? 'S'
                    : orientation_ == Orientation::Sagittal ? 'R'
                                                            : 'A';
  const double shown = orientation_ == Orientation::Coronal ? -offset : offset;
  setHeaderText(QStringLiteral("%1  %2   %3: %4 mm")
                    .arg(name().left(1))
                    .arg(orientation_ == Orientation::Axial      ? QStringLiteral("Axial")
                         : orientation_ == Orientation::Sagittal ? QStringLiteral("Sagittal")
                                                                 : QStringLiteral("Coronal"))
                    .arg(axis)
                    .arg(shown, 0, 'f', 1));
}

void SliceView::rasOfPixel(int x, int y, double ras[3]) const
{
  worldOfPixel(x, y, ras);
}

bool SliceView::eventFilter(QObject* watched, QEvent* event)
{
  // The wheel scrolls through the slices, as in Slicer and PACS viewers; with Ctrl it zooms
  // (VTK's image style does that with the plain wheel otherwise).
  if (watched == vtkWidget() && event->type() == QEvent::Wheel)
  {
    auto* wheel = static_cast<QWheelEvent*>(event);
    if (!(wheel->modifiers() & Qt::ControlModifier))
    {
      const int delta = wheel->angleDelta().y();
      if (delta != 0)
      {
        step(delta > 0 ? 1 : -1);
      }
      return true;
    }
  }
  if (watched == vtkWidget() && event->type() == QEvent::KeyPress)
  {
    auto* key = static_cast<QKeyEvent*>(event);
    if (key->key() == Qt::Key_Left || key->key() == Qt::Key_Down)
    {
      step(-1);
      return true;
    }
    if (key->key() == Qt::Key_Right || key->key() == Qt::Key_Up)
    {
      step(1);
      return true;
    }
    if (key->key() == Qt::Key_R)
    {
      resetView();
      return true;
    }
    if (key->key() == Qt::Key_W)
    {
      emit windowToggleRequested();
      return true;
    }
  }
  return RenderView::eventFilter(watched, event);
}

// ---------------------------------------------------------------------------------------------
// ThreeDView

struct ThreeDView::Lod
{
  struct Proxy
  {
    vtkSmartPointer<vtkPolyDataMapper> full;
    vtkSmartPointer<vtkPolyDataMapper> proxy;
  };
  std::map<vtkActor*, Proxy> proxies;
  bool interacting = false;
  int multiSamples = 0;
  vtkNew<vtkCellPicker> picker;
  vtkNew<vtkCallbackCommand> start;
  vtkNew<vtkCallbackCommand> end;
};

ThreeDView::ThreeDView(QWidget* parent)
    : RenderView(QStringLiteral("3D"), QStringLiteral("1  3D"), QColor(0x74, 0x78, 0xBE), parent),
      lod_(std::make_unique<Lod>())
{
  vtkRenderer* r = renderer();
  // Slicer's 3D view background: light lavender below, blue above.
  r->SetBackground(0.7568627, 0.7647059, 0.9098039);
  r->SetBackground2(0.4549020, 0.4705882, 0.7450980);
  r->GradientBackgroundOn();
  r->TwoSidedLightingOn();
  vtkNew<QuietTrackballStyle> style;
  vtkWidget()->interactor()->SetInteractorStyle(style);
  lod_->picker->SetTolerance(0.0005);
  lod_->start->SetClientData(this);
  lod_->start->SetCallback([](vtkObject*, unsigned long, void* client, void*)
                           { static_cast<ThreeDView*>(client)->startInteraction(); });
  lod_->end->SetClientData(this);
  lod_->end->SetCallback([](vtkObject*, unsigned long, void* client, void*)
                         { static_cast<ThreeDView*>(client)->endInteraction(); });
  style->AddObserver(vtkCommand::StartInteractionEvent, lod_->start);
  style->AddObserver(vtkCommand::EndInteractionEvent, lod_->end);
}

ThreeDView::~ThreeDView() = default;

bool ThreeDView::interacting() const
{
  return lod_->interacting;
}

long long ThreeDView::proxyTriangles() const
{
  long long total = 0;
  for (const auto& [actor, proxy] : lod_->proxies)
  {
    total += vtkPolyData::SafeDownCast(proxy.proxy->GetInput())->GetNumberOfPolys();
  }
  return total;
}

void ThreeDView::startInteraction()
{
  lod_->interacting = true;
  // Without multisampling while the camera moves (llvmpipe pays for every sample); the still
  // frame gets it back.
  lod_->multiSamples = renderWindow()->GetMultiSamples();
  renderWindow()->SetMultiSamples(0);
  for (auto& [actor, proxy] : lod_->proxies)
  {
    actor->SetMapper(proxy.proxy);
  }
}

void ThreeDView::endInteraction()
{
  lod_->interacting = false;
  renderWindow()->SetMultiSamples(lod_->multiSamples);
  for (auto& [actor, proxy] : lod_->proxies)
  {
    actor->SetMapper(proxy.full);
  }
  render();
}

bool ThreeDView::pick(int x, int y, double ras[3]) const
{
  const int height = devicePixels(vtkWidget(), vtkWidget()->height());
  if (!lod_->picker->Pick(devicePixels(vtkWidget(), x), height - 1 - devicePixels(vtkWidget(), y),
                          0.0, renderer()))
  {
    return false;
  }
  if (lod_->picker->GetCellId() < 0)
  {
    return false;
  }
  lod_->picker->GetPickPosition(ras);
  return true;
}

// ---------------------------------------------------------------------------------------------
// FlatView

FlatView::FlatView(QWidget* parent)
    : RenderView(QStringLiteral("flat"), QStringLiteral("Flat dissection view"),
                 QColor(0x5A, 0x5A, 0x62), parent)
{
  renderer()->SetBackground(0.12, 0.12, 0.14);
  renderer()->TwoSidedLightingOff();
  camera()->ParallelProjectionOn();
  camera()->SetPosition(0, 0, 1000);
  camera()->SetFocalPoint(0, 0, 0);
  camera()->SetViewUp(0, 1, 0);
  auto* label = new QLabel(tr("Overlay:"), this);
  label->setPalette(headerLayout()->parentWidget()->palette());
  headerLayout()->addWidget(label);
  overlay_ = new QComboBox(this);
  overlay_->setObjectName("FlatOverlay");
  overlay_->setSizeAdjustPolicy(QComboBox::AdjustToContents);
  overlay_->addItem(tr("None (shaded wall)"), QString());
  headerLayout()->addWidget(overlay_);
  vtkNew<FlatInteractorStyle> style;
  style->SetInteractionModeToImage2D();
  vtkWidget()->interactor()->SetInteractorStyle(style);
}

FlatView::~FlatView() = default;

void FlatView::frame(vtkPolyData* flat)
{
  if (!flat || flat->GetNumberOfPoints() == 0)
  {
    return;
  }
  double b[6];
  flat->GetBounds(b);
  const double cx = 0.5 * (b[0] + b[1]), cy = 0.5 * (b[2] + b[3]);
  camera()->SetFocalPoint(cx, cy, 0);
  camera()->SetPosition(cx, cy, 1000);
  const double aspect = std::max(
      1e-3, vtkWidget()->height() > 0 ? double(vtkWidget()->width()) / vtkWidget()->height() : 1.0);
  const double halfWidth = 0.5 * (b[1] - b[0]), halfHeight = 0.5 * (b[3] - b[2]);
  // Upright (the axial coordinate up the view) or lying (along it, the first end on the left):
  // whichever shows the rectangle larger in this view.
  const double upright = std::max(halfHeight, halfWidth / aspect);
  const double lying = std::max(halfWidth, halfHeight / aspect);
  // Strips stand side by side, as laid out: turned, they would stack, and their order and
  // labels would read down the view.
  const bool strips = flat->GetFieldData()->GetArray(arrays::FlatStrips) != nullptr;
  if (strips || upright <= lying)
  {
    camera()->SetViewUp(0, 1, 0);
  }
  else
  {
    camera()->SetViewUp(-1, 0, 0);
  }
  camera()->SetParallelScale(1.04 * (strips ? upright : std::min(upright, lying)));
  camera()->SetClippingRange(1.0, 2000.0);
}

// ---------------------------------------------------------------------------------------------
// DisplayManager

struct DisplayManager::Private
{
  ThreeDView* threeD = nullptr;
  FlatView* flatView = nullptr;
  std::array<SliceView*, 3> slices{};
  vtkTubularScene* scene = nullptr;
  vtkNew<vtkCallbackCommand> sceneCallback;
  vtkNew<vtkCallbackCommand> nodeCallback;
  vtkNew<vtkCallbackCommand> flatRenderCallback;
  vtkNew<vtkCallbackCommand> threeDRenderCallback;
  std::map<vtkTubularNode*, unsigned long> observed;

  struct Entry
  {
    vtkMTimeType builtFor = 0;
    std::vector<vtkSmartPointer<vtkProp>> props3D;
    std::vector<vtkSmartPointer<vtkProp>> propsFlat;
    vtkSmartPointer<vtkActor> modelActor; // the model's surface in 3D
    vtkSmartPointer<vtkActor> flatActor;
  };
  std::map<vtkTubularNode*, Entry> entries;
  vtkTubularModelNode* flatModel = nullptr; // chosen, or nullptr for the latest
  vtkTubularModelNode* shownFlat = nullptr;
  vtkTubularVolumeNode* background = nullptr;
  std::string overlay;
  vtkSmartPointer<vtkScalarBarActor> overlayBar;
  std::function<bool(const double[3], double[2])> surfaceToFlat;
  bool updatePending = false;
  bool frameFlat = false;

  vtkNew<vtkSphereSource> sphere;
  vtkNew<vtkDiskSource> disk;
  vtkNew<vtkDiskSource> ring;
  vtkNew<vtkActor> marker3D;
  vtkNew<vtkActor> markerFlat;
  vtkNew<vtkActor> markerFlatRing;
  bool haveMarker = false;
  double marker[3] = {0, 0, 0};
  double markerFlatPoint[2] = {0, 0};
  bool markerInFlat = false;
  double sceneSize = 100.0;
  std::vector<vtkActor*> flatGlyphs; // scaled with the flat view's zoom
  // The flat view's millimetre scale bar: a line of a round length at the bottom left, its
  // length in mm; the shown flat model's millimetres per world unit (0: no bar).
  vtkNew<vtkPoints> scaleBarPoints;
  vtkNew<vtkActor2D> scaleBar;
  vtkNew<vtkTextActor> scaleBarText;
  double millimetresPerUnit = 0.0;
  double markerMillimetresPerUnit = 0.0;

  void updateScaleBar();
};

void DisplayManager::Private::updateScaleBar()
{
  vtkRenderer* renderer = flatView->renderer();
  const int* size = renderer->GetSize();
  if (!(millimetresPerUnit > 0.0) || size[1] <= 0 || !shownFlat)
  {
    scaleBar->SetVisibility(false);
    scaleBarText->SetVisibility(false);
    return;
  }
  // Parallel projection: the view's height is twice the parallel scale.
  const double mmPerPixel =
      millimetresPerUnit * 2.0 * flatView->camera()->GetParallelScale() / size[1];
  // The round length (1, 2 or 5 times a power of ten) nearest a sixth of the view's width.
  const double wanted = mmPerPixel * size[0] / 6.0;
  const double power = std::pow(10.0, std::floor(std::log10(wanted)));
  double length = power;
  for (double step : {2.0, 5.0, 10.0})
  {
    if (std::abs(step * power - wanted) < std::abs(length - wanted))
    {
      length = step * power;
    }
  }
  const double pixels = length / mmPerPixel, x0 = 16.0, y0 = 14.0;
  scaleBarPoints->SetPoint(0, x0, y0 + 5.0, 0.0);
  scaleBarPoints->SetPoint(1, x0, y0, 0.0);
  scaleBarPoints->SetPoint(2, x0 + pixels, y0, 0.0);
  scaleBarPoints->SetPoint(3, x0 + pixels, y0 + 5.0, 0.0);
  scaleBarPoints->Modified();
  // Where the map shrinks (a dome, a pouch) or stretches the wall, at the marker: a line above.
  std::ostringstream text;
  if (markerInFlat && markerMillimetresPerUnit > 0.0)
  {
    const double ratio = markerMillimetresPerUnit / millimetresPerUnit;
    if (ratio > 1.15 || ratio < 1.0 / 1.15)
    {
      text.precision(2);
      text << "at the marker: shown " << (ratio > 1.0 ? ratio : 1.0 / ratio) << "x "
           << (ratio > 1.0 ? "smaller" : "larger") << "\n";
      text.precision(6);
    }
  }
  text << length << " mm";
  scaleBarText->SetInput(text.str().c_str());
  scaleBarText->SetPosition(x0 + pixels + 6.0, y0 - 4.0);
  scaleBar->SetVisibility(true);
  scaleBarText->SetVisibility(true);
}

DisplayManager::DisplayManager(ThreeDView* threeD, FlatView* flat, std::array<SliceView*, 3> slices,
                               QObject* parent)
    : QObject(parent), d(std::make_unique<Private>())
{
  d->threeD = threeD;
  d->flatView = flat;
  d->slices = slices;
  d->sceneCallback->SetClientData(this);
  d->sceneCallback->SetCallback(
      [](vtkObject*, unsigned long event, void* client, void* data)
      {
        auto* self = static_cast<DisplayManager*>(client);
        auto* node = static_cast<vtkTubularNode*>(data);
        if (event == vtkTubularScene::NodeAddedEvent)
        {
          self->nodeAdded(node);
        }
        else if (event == vtkTubularScene::NodeRemovedEvent)
        {
          self->nodeRemoved(node);
        }
      });
  d->nodeCallback->SetClientData(this);
  d->nodeCallback->SetCallback(
      [](vtkObject* caller, unsigned long, void* client, void*) {
        static_cast<DisplayManager*>(client)->nodeModified(static_cast<vtkTubularNode*>(caller));
      });

  d->sphere->SetThetaResolution(24);
  d->sphere->SetPhiResolution(16);
  d->sphere->SetRadius(1.0);
  d->disk->SetInnerRadius(0.0);
  d->disk->SetOuterRadius(1.0);
  d->disk->SetCircumferentialResolution(32);
  d->ring->SetInnerRadius(1.0);
  d->ring->SetOuterRadius(1.45);
  d->ring->SetCircumferentialResolution(32);
  const auto glyph = [](vtkActor* actor, vtkAlgorithm* source)
  {
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputConnection(source->GetOutputPort());
    actor->SetMapper(mapper);
    actor->PickableOff();
    actor->VisibilityOff();
  };
  glyph(d->marker3D, d->sphere);
  unlit(d->marker3D, {0.1, 1.0, 0.1});
  glyph(d->markerFlat, d->disk);
  unlit(d->markerFlat, {0.1, 1.0, 0.1});
  glyph(d->markerFlatRing, d->ring);
  unlit(d->markerFlatRing, {0.0, 0.0, 0.0});
  threeD->renderer()->AddActor(d->marker3D);
  flat->renderer()->AddActor(d->markerFlat);
  flat->renderer()->AddActor(d->markerFlatRing);

  {
    d->scaleBarPoints->SetNumberOfPoints(4);
    vtkNew<vtkCellArray> lines;
    const vtkIdType ids[4] = {0, 1, 2, 3};
    lines->InsertNextCell(4, ids);
    vtkNew<vtkPolyData> bar;
    bar->SetPoints(d->scaleBarPoints);
    bar->SetLines(lines);
    vtkNew<vtkPolyDataMapper2D> mapper;
    mapper->SetInputData(bar);
    d->scaleBar->SetMapper(mapper);
    d->scaleBar->GetProperty()->SetColor(0.95, 0.95, 0.95);
    d->scaleBar->GetProperty()->SetLineWidth(2.0);
    d->scaleBarText->GetTextProperty()->SetFontSize(13);
    d->scaleBarText->GetTextProperty()->SetColor(0.95, 0.95, 0.95);
    d->scaleBarText->GetTextProperty()->SetBackgroundColor(0.1, 0.1, 0.12);
    d->scaleBarText->GetTextProperty()->SetBackgroundOpacity(0.65);
    d->scaleBar->SetVisibility(false);
    d->scaleBarText->SetVisibility(false);
    flat->renderer()->AddViewProp(d->scaleBar);
    flat->renderer()->AddViewProp(d->scaleBarText);
  }
  // Flat glyphs keep their size on screen as the view zooms.
  d->flatRenderCallback->SetClientData(d.get());
  d->flatRenderCallback->SetCallback(
      [](vtkObject*, unsigned long, void* client, void*)
      {
        auto* p = static_cast<Private*>(client);
        const double scale = 0.018 * p->flatView->camera()->GetParallelScale();
        p->markerFlat->SetScale(scale);
        p->markerFlatRing->SetScale(scale);
        for (vtkActor* actor : p->flatGlyphs)
        {
          actor->SetScale(0.7 * scale);
        }
        p->updateScaleBar();
      });
  flat->renderer()->AddObserver(vtkCommand::StartEvent, d->flatRenderCallback);
  // The 3D marker too keeps its size on screen: a few percent of the view's height at its depth.
  d->threeDRenderCallback->SetClientData(d.get());
  d->threeDRenderCallback->SetCallback(
      [](vtkObject*, unsigned long, void* client, void*)
      {
        auto* p = static_cast<Private*>(client);
        vtkCamera* camera = p->threeD->camera();
        double position[3];
        camera->GetPosition(position);
        const double distance = std::sqrt(vtkMath::Distance2BetweenPoints(position, p->marker));
        const double halfHeight =
            camera->GetParallelProjection()
                ? camera->GetParallelScale()
                : distance * std::tan(vtkMath::RadiansFromDegrees(0.5 * camera->GetViewAngle()));
        p->marker3D->SetScale(std::max(1e-3, 0.035 * halfHeight));
      });
  threeD->renderer()->AddObserver(vtkCommand::StartEvent, d->threeDRenderCallback);

  connect(flat->overlaySelector(), QOverload<int>::of(&QComboBox::activated), this,
          [this](int index)
          {
            std::string error;
            setOverlay(d->flatView->overlaySelector()->itemData(index).toString().toStdString(),
                       error);
          });
}

DisplayManager::~DisplayManager()
{
  setScene(nullptr);
}

void DisplayManager::setScene(vtkTubularScene* scene)
{
  if (d->scene)
  {
    d->scene->RemoveObserver(d->sceneCallback);
    for (auto& [node, tag] : d->observed)
    {
      node->RemoveObserver(tag);
    }
    d->observed.clear();
  }
  d->scene = scene;
  if (scene)
  {
    scene->AddObserver(vtkTubularScene::NodeAddedEvent, d->sceneCallback);
    scene->AddObserver(vtkTubularScene::NodeRemovedEvent, d->sceneCallback);
    for (int i = 0; i < scene->GetNumberOfNodes(); ++i)
    {
      nodeAdded(scene->GetNthNode(i));
    }
  }
  scheduleUpdate();
}

void DisplayManager::nodeAdded(vtkTubularNode* node)
{
  if (!node || d->observed.count(node))
  {
    return;
  }
  d->observed[node] = node->AddObserver(vtkCommand::ModifiedEvent, d->nodeCallback);
  if (display::isFlatModel(node) && !d->flatModel)
  {
    d->frameFlat = true;
  }
  scheduleUpdate();
}

void DisplayManager::nodeRemoved(vtkTubularNode* node)
{
  const auto found = d->observed.find(node);
  if (found != d->observed.end())
  {
    node->RemoveObserver(found->second);
    d->observed.erase(found);
  }
  if (node == d->flatModel)
  {
    d->flatModel = nullptr;
  }
  if (node == d->shownFlat)
  {
    d->shownFlat = nullptr;
    d->haveMarker = false;
  }
  if (node == d->background)
  {
    d->background = nullptr;
  }
  // The slice views and the flat glyph list must not keep the node's data until update().
  d->flatGlyphs.clear();
  if (vtkTubularVolumeNode::SafeDownCast(node))
  {
    for (SliceView* slice : d->slices)
    {
      slice->setVolumes(nullptr, nullptr);
    }
  }
  // Actors go now: the node may be deleted once the scene lets it go.
  const auto entry = d->entries.find(node);
  if (entry != d->entries.end())
  {
    for (auto& prop : entry->second.props3D)
    {
      d->threeD->renderer()->RemoveViewProp(prop);
    }
    for (auto& prop : entry->second.propsFlat)
    {
      d->flatView->renderer()->RemoveViewProp(prop);
    }
    if (entry->second.modelActor)
    {
      d->threeD->lod_->proxies.erase(entry->second.modelActor.Get());
    }
    d->entries.erase(entry);
  }
  scheduleUpdate();
}

void DisplayManager::nodeModified(vtkTubularNode*)
{
  scheduleUpdate();
}

void DisplayManager::scheduleUpdate()
{
  if (!d->updatePending)
  {
    d->updatePending = true;
    QTimer::singleShot(0, this, [this] { update(); });
  }
}

void DisplayManager::setFlatModel(vtkTubularModelNode* flat)
{
  d->flatModel = flat;
  d->frameFlat = true;
  update();
}

vtkTubularModelNode* DisplayManager::flatModel() const
{
  return d->shownFlat;
}

void DisplayManager::setSurfaceToFlat(std::function<bool(const double[3], double[2])> mapping)
{
  d->surfaceToFlat = std::move(mapping);
  for (auto& [node, entry] : d->entries)
  {
    if (vtkTubularMarkupsNode::SafeDownCast(node))
    {
      entry.builtFor = 0;
    }
  }
  scheduleUpdate();
}

vtkTubularVolumeNode* DisplayManager::backgroundVolume() const
{
  return d->background;
}

std::string DisplayManager::overlay() const
{
  return d->overlay;
}

bool DisplayManager::setOverlay(const std::string& arrayName, std::string& error)
{
  vtkPolyData* flat = d->shownFlat ? d->shownFlat->GetPolyData() : nullptr;
  if (!arrayName.empty())
  {
    if (!flat)
    {
      error = "the flat view shows no flat model to overlay '" + arrayName + "' on";
      return false;
    }
    if (!flat->GetCellData()->GetArray(arrayName.c_str()) &&
        !flat->GetPointData()->GetArray(arrayName.c_str()))
    {
      error = "the flat model '" + std::string(d->shownFlat->GetName()) +
              "' has no cell or point array '" + arrayName + "'";
      return false;
    }
  }
  d->overlay = arrayName;
  if (d->shownFlat)
  {
    d->entries[d->shownFlat].builtFor = 0;
  }
  update();
  return true;
}

void DisplayManager::setMarker(const double ras[3], const double* flat)
{
  d->haveMarker = true;
  std::copy(ras, ras + 3, d->marker);
  d->markerInFlat = flat != nullptr;
  if (flat)
  {
    d->markerFlatPoint[0] = flat[0];
    d->markerFlatPoint[1] = flat[1];
  }
  update();
}

void DisplayManager::setMarkerScale(double millimetresPerUnit)
{
  d->markerMillimetresPerUnit = millimetresPerUnit;
}

bool DisplayManager::marker(double ras[3]) const
{
  if (d->haveMarker)
  {
    std::copy(d->marker, d->marker + 3, ras);
  }
  return d->haveMarker;
}

void DisplayManager::update()
{
  d->updatePending = false;
  vtkTubularScene* scene = d->scene;
  std::vector<vtkTubularNode*> nodes;
  for (int i = 0; scene && i < scene->GetNumberOfNodes(); ++i)
  {
    nodes.push_back(scene->GetNthNode(i));
  }

  // The scene's size, for glyphs.
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  vtkTubularModelNode* latestFlat = nullptr;
  vtkTubularVolumeNode* background = nullptr;
  vtkTubularVolumeNode* labels = nullptr;
  for (vtkTubularNode* node : nodes)
  {
    if (!display::visible(node))
    {
      continue;
    }
    auto* model = vtkTubularModelNode::SafeDownCast(node);
    if (model && model->GetPolyData() && model->GetPolyData()->GetNumberOfPoints() > 0)
    {
      if (display::isFlatModel(model))
      {
        latestFlat = model;
        continue;
      }
      double b[6];
      model->GetPolyData()->GetBounds(b);
      for (int k = 0; k < 3; ++k)
      {
        lo[k] = std::min(lo[k], b[2 * k]);
        hi[k] = std::max(hi[k], b[2 * k + 1]);
      }
    }
    if (auto* volume = vtkTubularVolumeNode::SafeDownCast(node); volume && volume->GetImageData())
    {
      if (std::string(volume->GetNodeTagName()) == "LabelMap")
      {
        labels = volume;
      }
      else
      {
        background = volume;
      }
    }
  }
  d->sceneSize = lo[0] <= hi[0] ? std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) +
                                            (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                                            (hi[2] - lo[2]) * (hi[2] - lo[2]))
                                : 100.0;
  vtkTubularModelNode* shownFlat =
      d->flatModel && display::visible(d->flatModel) ? d->flatModel : latestFlat;
  const bool flatChanged = shownFlat != d->shownFlat;
  d->shownFlat = shownFlat;
  if (flatChanged && shownFlat)
  {
    d->frameFlat = true;
  }

  const double glyphRadius = std::clamp(0.004 * d->sceneSize, 0.5, 3.0);
  d->flatGlyphs.clear();
  for (vtkTubularNode* node : nodes)
  {
    Private::Entry& entry = d->entries[node];
    const bool isFlat = display::isFlatModel(node);
    const bool rebuild = entry.builtFor != node->GetMTime() ||
                         (isFlat && (node == shownFlat) != bool(entry.flatActor));
    auto* model = vtkTubularModelNode::SafeDownCast(node);
    auto* markups = vtkTubularMarkupsNode::SafeDownCast(node);
    if (rebuild)
    {
      for (auto& prop : entry.props3D)
      {
        d->threeD->renderer()->RemoveViewProp(prop);
      }
      for (auto& prop : entry.propsFlat)
      {
        d->flatView->renderer()->RemoveViewProp(prop);
      }
      if (entry.modelActor)
      {
        d->threeD->lod_->proxies.erase(entry.modelActor.Get());
      }
      entry = Private::Entry();
      entry.builtFor = node->GetMTime();
      if (model && model->GetPolyData() && !isFlat)
      {
        vtkNew<vtkPolyDataMapper> mapper;
        mapper->SetInputData(smoothShaded(model->GetPolyData()));
        mapper->ScalarVisibilityOff();
        vtkNew<vtkActor> actor;
        actor->SetMapper(mapper);
        entry.modelActor = actor;
        entry.props3D.push_back(actor.Get());
        d->threeD->renderer()->AddActor(actor);
        if (model->GetPolyData()->GetNumberOfPolys() > ThreeDView::kProxyThreshold)
        {
          vtkNew<vtkPolyDataMapper> proxy;
          proxy->SetInputData(
              smoothShaded(proxyOf(model->GetPolyData(), ThreeDView::kProxyTarget)));
          proxy->ScalarVisibilityOff();
          d->threeD->lod_->proxies[actor.Get()] = {mapper.Get(), proxy.Get()};
          if (d->threeD->interacting())
          {
            actor->SetMapper(proxy);
          }
        }
      }
      else if (model && model->GetPolyData() && isFlat && node == shownFlat)
      {
        vtkPolyData* flat = model->GetPolyData();
        vtkNew<vtkPolyDataMapper> mapper;
        mapper->SetInputData(flat);
        mapper->ScalarVisibilityOff();
        vtkNew<vtkActor> actor;
        actor->SetMapper(mapper);
        detail::setTissueLook(actor->GetProperty());
        if (!d->overlay.empty())
        {
          if (vtkSmartPointer<vtkScalarBarActor> bar = detail::colourByArray(
                  flat, mapper, actor, d->overlay, {0.0, 0.0}, false, d->overlay))
          {
            entry.propsFlat.push_back(bar.Get());
            d->flatView->renderer()->AddViewProp(bar);
          }
        }
        entry.flatActor = actor;
        entry.propsFlat.push_back(actor.Get());
        d->flatView->renderer()->AddActor(actor);
        d->millimetresPerUnit = display::millimetresPerFlatUnit(flat);
        // Several strips: each one's segment (or, one segment in pieces, its part of the
        // length) above it.
        std::vector<FlatStrip> strips;
        try
        {
          strips = readFlatStrips(flat);
        }
        catch (const Error&)
        {
          // A damaged strip table: the wall still shows; the navigation says what is wrong.
        }
        const double scale = [flat]
        {
          vtkDataArray* f = flat->GetFieldData()->GetArray(arrays::FlatScale);
          return f && f->GetNumberOfTuples() ? f->GetTuple1(0) : 1.0;
        }();
        for (size_t k = 0; k < strips.size(); ++k)
        {
          const FlatStrip& strip = strips[k];
          const Eigen::Vector2d top = strip.place({0.5 * kTwoPi, strip.to});
          vtkNew<vtkBillboardTextActor3D> text;
          text->SetInput(stripLabel(strips, k).c_str());
          text->SetPosition(scale * top.x(), scale * top.y(), 0.5);
          text->GetTextProperty()->SetColor(0.92, 0.92, 0.92);
          text->GetTextProperty()->SetFontSize(15);
          text->GetTextProperty()->SetJustificationToCentered();
          text->SetDisplayOffset(0, 6);
          entry.propsFlat.push_back(text.Get());
          d->flatView->renderer()->AddViewProp(text);
        }
        // The overlay choices: the flat model's scalar arrays.
        QComboBox* choices = d->flatView->overlaySelector();
        choices->clear();
        choices->addItem(QObject::tr("None (shaded wall)"), QString());
        for (vtkDataSetAttributes* data :
             {static_cast<vtkDataSetAttributes*>(flat->GetCellData()),
              static_cast<vtkDataSetAttributes*>(flat->GetPointData())})
        {
          for (int a = 0; a < data->GetNumberOfArrays(); ++a)
          {
            vtkDataArray* array = data->GetArray(a);
            if (array && array->GetName() && array->GetNumberOfComponents() == 1)
            {
              choices->addItem(QString::fromUtf8(array->GetName()),
                               QString::fromUtf8(array->GetName()));
            }
          }
        }
        choices->setCurrentIndex(
            std::max(0, choices->findData(QString::fromStdString(d->overlay))));
      }
      else if (auto* volume = vtkTubularVolumeNode::SafeDownCast(node);
               volume && volume->GetImageData())
      {
        // A volume shows its box in 3D, as Slicer's does: the outline of its voxel centres'
        // extent through its IJK-to-RAS matrix.
        int extent[6];
        volume->GetImageData()->GetExtent(extent);
        vtkNew<vtkMatrix4x4> ijkToRas;
        volume->GetIJKToRASMatrix(ijkToRas);
        vtkNew<vtkPoints> corners;
        for (int c = 0; c < 8; ++c)
        {
          const double ijk[4] = {static_cast<double>(extent[(c & 1) ? 1 : 0]),
                                 static_cast<double>(extent[(c & 2) ? 3 : 2]),
                                 static_cast<double>(extent[(c & 4) ? 5 : 4]), 1.0};
          double ras[4];
          ijkToRas->MultiplyPoint(ijk, ras);
          corners->InsertNextPoint(ras);
        }
        vtkNew<vtkCellArray> edges;
        for (int c = 0; c < 8; ++c)
        {
          for (const int bit : {1, 2, 4})
          {
            if (!(c & bit))
            {
              const vtkIdType ids[2] = {c, c | bit};
              edges->InsertNextCell(2, ids);
            }
          }
        }
        vtkNew<vtkPolyData> box;
        box->SetPoints(corners);
        box->SetLines(edges);
        vtkNew<vtkPolyDataMapper> mapper;
        mapper->SetInputData(box);
        vtkNew<vtkActor> actor;
        actor->SetMapper(mapper);
        actor->GetProperty()->SetColor(1.0, 1.0, 1.0);
        actor->GetProperty()->SetLineWidth(1.5);
        actor->PickableOff();
        entry.props3D.push_back(actor.Get());
        d->threeD->renderer()->AddActor(actor);
      }
      else if (markups && markups->GetNumberOfControlPoints() > 0)
      {
        const std::string type = markups->GetMarkupType();
        const int n = markups->GetNumberOfControlPoints();
        std::vector<std::array<double, 3>> points(n);
        for (int i = 0; i < n; ++i)
        {
          markups->GetNthControlPointPosition(i, points[i].data());
        }
        const std::array<double, 3> rgb = display::colour(node);
        if (type == "Fiducial")
        {
          // Polyp candidates and the like: rings in the flat view (so the wall under them
          // shows), and a reviewed-away point ("rejected: ..." in its description) not at all.
          const char* glyphName = markups->GetAttribute(display::Glyph);
          const bool rings = glyphName && std::string(glyphName) == "ring";
          for (int i = 0; i < n; ++i)
          {
            const char* description = markups->GetNthControlPointDescription(i);
            if (description && std::string(description).rfind("rejected: ", 0) == 0)
            {
              continue;
            }
            vtkNew<vtkActor> ball;
            vtkNew<vtkPolyDataMapper> mapper;
            mapper->SetInputConnection(d->sphere->GetOutputPort());
            ball->SetMapper(mapper);
            ball->SetPosition(points[i].data());
            ball->SetScale(glyphRadius);
            ball->GetProperty()->SetColor(rgb[0], rgb[1], rgb[2]);
            if (rings)
            {
              // A candidate's ball must not hide the lesion it marks in a close-up.
              ball->GetProperty()->SetOpacity(0.3);
            }
            ball->PickableOff();
            entry.props3D.push_back(ball.Get());
            d->threeD->renderer()->AddActor(ball);
            vtkNew<vtkBillboardTextActor3D> text;
            text->SetInput(markups->GetNthControlPointLabel(i));
            text->SetPosition(points[i][0], points[i][1], points[i][2]);
            text->GetTextProperty()->SetColor(rgb[0], rgb[1], rgb[2]);
            text->GetTextProperty()->SetFontSize(16);
            text->GetTextProperty()->SetJustificationToLeft();
            text->SetDisplayOffset(8, 8);
            text->PickableOff();
            entry.props3D.push_back(text.Get());
            d->threeD->renderer()->AddViewProp(text);
            double flat[2];
            if (d->surfaceToFlat && d->surfaceToFlat(points[i].data(), flat))
            {
              vtkNew<vtkActor> dot;
              vtkNew<vtkPolyDataMapper> dotMapper;
              dotMapper->SetInputConnection(rings ? d->ring->GetOutputPort()
                                                  : d->disk->GetOutputPort());
              dot->SetMapper(dotMapper);
              dot->SetPosition(flat[0], flat[1], 0.5);
              unlit(dot, rgb);
              dot->PickableOff();
              entry.propsFlat.push_back(dot.Get());
              d->flatView->renderer()->AddActor(dot);
            }
          }
        }
        else
        {
          vtkNew<vtkPoints> linePoints;
          vtkNew<vtkCellArray> lines;
          lines->InsertNextCell(type == "ClosedCurve" ? n + 1 : n);
          for (int i = 0; i < n; ++i)
          {
            linePoints->InsertNextPoint(points[i].data());
            lines->InsertCellPoint(i);
          }
          if (type == "ClosedCurve")
          {
            lines->InsertCellPoint(0);
          }
          vtkNew<vtkPolyData> line;
          line->SetPoints(linePoints);
          line->SetLines(lines);
          vtkNew<vtkPolyDataMapper> mapper;
          mapper->SetInputData(line);
          vtkNew<vtkActor> actor;
          actor->SetMapper(mapper);
          actor->GetProperty()->SetColor(rgb[0], rgb[1], rgb[2]);
          actor->GetProperty()->SetLineWidth(type == "Line" ? 3.0 : 2.0);
          actor->PickableOff();
          entry.props3D.push_back(actor.Get());
          d->threeD->renderer()->AddActor(actor);
          if (type == "Line" && n == 2)
          {
            const double length =
                std::sqrt((points[1][0] - points[0][0]) * (points[1][0] - points[0][0]) +
                          (points[1][1] - points[0][1]) * (points[1][1] - points[0][1]) +
                          (points[1][2] - points[0][2]) * (points[1][2] - points[0][2]));
            const std::string label = QString::number(length, 'f', 1).toStdString() + " mm";
            vtkNew<vtkBillboardTextActor3D> text;
            text->SetInput(label.c_str());
            text->SetPosition(0.5 * (points[0][0] + points[1][0]),
                              0.5 * (points[0][1] + points[1][1]),
                              0.5 * (points[0][2] + points[1][2]));
            text->GetTextProperty()->SetColor(rgb[0], rgb[1], rgb[2]);
            text->GetTextProperty()->SetFontSize(16);
            text->SetDisplayOffset(8, 8);
            text->PickableOff();
            entry.props3D.push_back(text.Get());
            d->threeD->renderer()->AddViewProp(text);
            double a[2], b[2];
            if (d->surfaceToFlat && d->surfaceToFlat(points[0].data(), a) &&
                d->surfaceToFlat(points[1].data(), b))
            {
              vtkNew<vtkPoints> flatPoints;
              flatPoints->InsertNextPoint(a[0], a[1], 0.5);
              flatPoints->InsertNextPoint(b[0], b[1], 0.5);
              vtkNew<vtkCellArray> flatLines;
              const vtkIdType ids[2] = {0, 1};
              flatLines->InsertNextCell(2, ids);
              vtkNew<vtkPolyData> flatLine;
              flatLine->SetPoints(flatPoints);
              flatLine->SetLines(flatLines);
              vtkNew<vtkPolyDataMapper> flatMapper;
              flatMapper->SetInputData(flatLine);
              vtkNew<vtkActor> flatActor;
              flatActor->SetMapper(flatMapper);
              unlit(flatActor, rgb);
              flatActor->GetProperty()->SetLineWidth(3.0);
              entry.propsFlat.push_back(flatActor.Get());
              d->flatView->renderer()->AddActor(flatActor);
              vtkNew<vtkBillboardTextActor3D> flatText;
              flatText->SetInput(label.c_str());
              flatText->SetPosition(0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.5);
              flatText->GetTextProperty()->SetColor(rgb[0], rgb[1], rgb[2]);
              flatText->GetTextProperty()->SetFontSize(16);
              flatText->SetDisplayOffset(8, 8);
              entry.propsFlat.push_back(flatText.Get());
              d->flatView->renderer()->AddViewProp(flatText);
            }
          }
        }
      }
    }
    // Display properties (cheap; applied every time).
    const bool visible = display::visible(node);
    const std::array<double, 3> rgb = display::colour(node);
    const double alpha = display::opacity(node);
    if (entry.modelActor)
    {
      entry.modelActor->SetVisibility(visible);
      entry.modelActor->GetProperty()->SetColor(rgb[0], rgb[1], rgb[2]);
      entry.modelActor->GetProperty()->SetOpacity(alpha);
    }
    else
    {
      for (auto& prop : entry.props3D)
      {
        prop->SetVisibility(visible);
      }
    }
    for (auto& prop : entry.propsFlat)
    {
      prop->SetVisibility(visible);
      if (markups)
      {
        if (auto* actor = vtkActor::SafeDownCast(prop);
            actor && actor->GetMapper() &&
            (actor->GetMapper()->GetInputAlgorithm() == d->disk.Get() ||
             actor->GetMapper()->GetInputAlgorithm() == d->ring.Get()))
        {
          d->flatGlyphs.push_back(actor);
        }
      }
    }
  }
  // Entries of nodes that left the scene.
  for (auto it = d->entries.begin(); it != d->entries.end();)
  {
    if (std::find(nodes.begin(), nodes.end(), it->first) == nodes.end())
    {
      it = d->entries.erase(it);
    }
    else
    {
      ++it;
    }
  }

  // Marker.
  d->marker3D->SetVisibility(d->haveMarker);
  d->marker3D->SetPosition(d->marker);
  d->markerFlat->SetVisibility(d->haveMarker && d->markerInFlat && shownFlat);
  d->markerFlatRing->SetVisibility(d->haveMarker && d->markerInFlat && shownFlat);
  d->markerFlat->SetPosition(d->markerFlatPoint[0], d->markerFlatPoint[1], 0.8);
  d->markerFlatRing->SetPosition(d->markerFlatPoint[0], d->markerFlatPoint[1], 0.7);

  // Slice views.
  d->background = background;
  for (SliceView* slice : d->slices)
  {
    slice->setVolumes(background, labels);
  }
  if (d->frameFlat && shownFlat)
  {
    d->flatView->frame(shownFlat->GetPolyData());
    d->frameFlat = false;
  }
  d->threeD->renderer()->ResetCameraClippingRange();
  d->threeD->render();
  d->flatView->render();
  for (SliceView* slice : d->slices)
  {
    slice->render();
  }
}

} // namespace tubular::workbench
