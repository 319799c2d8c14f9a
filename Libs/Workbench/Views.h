#pragma once

// The Workbench's views: a 3D view, the flat dissection view and three slice views, each a
// QVTKOpenGLNativeWidget under a header bar in the view's colour, and the display manager that
// keeps their actors in step with the scene's nodes.

#include <QColor>
#include <QPointer>
#include <QString>
#include <QWidget>

#include <vtkSmartPointer.h>

#include <array>
#include <map>
#include <memory>
#include <string>

class QComboBox;
class QLabel;
class QHBoxLayout;
class QVTKOpenGLNativeWidget;
class vtkActor;
class vtkCamera;
class vtkImageSlice;
class vtkImageStack;
class vtkPolyData;
class vtkRenderWindow;
class vtkRenderer;
class vtkTubularModelNode;
class vtkTubularNode;
class vtkTubularScene;
class vtkTubularVolumeNode;

namespace tubular::workbench
{

/// Display attributes on nodes (saved with the scene like any attribute).
namespace display
{
inline constexpr const char* Visible = "Display.Visible"; // "1" | "0"
inline constexpr const char* Color = "Display.Color";     // "r,g,b" in [0, 1]
inline constexpr const char* Opacity = "Display.Opacity"; // [0, 1]
/// A point list's glyph in the flat view: "ring" (polyp candidates) or a filled disc (default).
inline constexpr const char* Glyph = "Display.Glyph";
bool visible(vtkTubularNode* node);
std::array<double, 3> colour(vtkTubularNode* node);
double opacity(vtkTubularNode* node);
/// Whether a model node holds a flat (unfolded) model, shown in the flat view.
bool isFlatModel(vtkTubularNode* node);
/// Whether the data panel lists the node (parameter nodes are the modules' own).
bool isListed(vtkTubularNode* node);
} // namespace display

/// A VTK view under a header bar. Pixels count from the top-left corner of the VTK widget.
class RenderView : public QWidget
{
  Q_OBJECT
public:
  RenderView(const QString& name, const QString& title, const QColor& colour,
             QWidget* parent = nullptr);
  ~RenderView() override;

  QString name() const { return name_; }
  QVTKOpenGLNativeWidget* vtkWidget() const { return widget_; }
  vtkRenderer* renderer() const;
  vtkRenderWindow* renderWindow() const;
  vtkCamera* camera() const;
  QHBoxLayout* headerLayout() const { return headerLayout_; }
  void setHeaderText(const QString& text);

  /// Renders now (when the view is on screen).
  void render();
  /// The widget pixel where a world (RAS) point is drawn; false behind the camera or outside.
  bool pixelOfWorld(const double world[3], int pixel[2]) const;
  /// The world point under a widget pixel, on the plane through the focal point.
  void worldOfPixel(int x, int y, double world[3]) const;

signals:
  /// A left click (press and release within a few pixels), in widget pixels.
  void clicked(int x, int y);
  /// A left double-click: the view asks to be shown alone (or no longer alone).
  void doubleClicked();
  /// N or P typed in the view: go to the next (+1) or previous (-1) finding.
  void findingStepRequested(int step);
  /// Up or Down typed in the 3D view: fly along the colon (mm; Shift: four times as far).
  void flyRequested(double millimetres);

protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

private:
  QString name_;
  QVTKOpenGLNativeWidget* widget_ = nullptr;
  QLabel* header_ = nullptr;
  QHBoxLayout* headerLayout_ = nullptr;
  struct Pipeline;
  std::unique_ptr<Pipeline> pipeline_;
  QPoint pressed_;
  bool pressing_ = false;
};

/// Axial (Red), sagittal (Yellow) and coronal (Green) slices of the background volume through
/// the crosshair, in Slicer's orientations (radiological: patient left on screen right).
class SliceView : public RenderView
{
  Q_OBJECT
public:
  enum class Orientation
  {
    Axial,
    Sagittal,
    Coronal
  };
  SliceView(const QString& name, Orientation orientation, QWidget* parent = nullptr);
  ~SliceView() override;

  /// The background volume and an optional label map shown over it (nullptr: none).
  void setVolumes(vtkTubularVolumeNode* background, vtkTubularVolumeNode* labels);
  void setWindowLevel(double window, double level);
  /// Moves the slice to the crosshair (RAS) along the view's normal and draws the crosshair.
  void setCrosshair(const double ras[3]);
  /// Centres the view on `ras` (the slice through it) with `field` mm across its height, as a
  /// reader confirms a finding in 2D; nothing without a volume.
  void centreOn(const double ras[3], double field);
  /// Moves the slice by `steps` voxels along the normal.
  void step(int steps);
  void resetView();
  /// The slice's RAS point under a widget pixel.
  void rasOfPixel(int x, int y, double ras[3]) const;

signals:
  /// W typed in the view: switch between the abdomen and lung windows.
  void windowToggleRequested();

protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

private:
  void placeCamera(const double focal[3]);
  void updateCrosshairActors();
  Orientation orientation_;
  struct Slices;
  std::unique_ptr<Slices> slices_;
};

/// The 3D view: models, markups and the navigation marker, Slicer's lavender background, a
/// level-of-detail proxy of large models while the camera moves.
class ThreeDView : public RenderView
{
  Q_OBJECT
public:
  explicit ThreeDView(QWidget* parent = nullptr);
  ~ThreeDView() override;
  /// The model surface point under a widget pixel (RAS); false when nothing is hit.
  bool pick(int x, int y, double ras[3]) const;
  /// Triangles above which a model gets a proxy for interaction, and the proxy's target size.
  static constexpr long long kProxyThreshold = 200000;
  static constexpr long long kProxyTarget = 30000;
  /// Triangles of the proxies shown while interacting.
  long long proxyTriangles() const;
  /// Whether the proxies are shown (between the interactor's start and end of interaction).
  bool interacting() const;
  /// Starts / ends interaction as the mouse does (for benchmarks).
  void startInteraction();
  void endInteraction();

private:
  friend class DisplayManager;
  struct Lod;
  std::unique_ptr<Lod> lod_;
};

/// The flat dissection view: the unfolded wall shaded as seen from the centreline, optionally
/// coloured by an overlay array; pans (left drag) and zooms (wheel, right drag) like an image
/// viewer.
class FlatView : public RenderView
{
  Q_OBJECT
public:
  explicit FlatView(QWidget* parent = nullptr);
  ~FlatView() override;
  QComboBox* overlaySelector() const { return overlay_; }
  /// Frames the rectangle of a flat model, upright or lying, whichever shows it larger.
  void frame(vtkPolyData* flat);

private:
  QComboBox* overlay_ = nullptr;
};

/// Keeps the views' actors in step with the scene: models in 3D (flat models in the flat view),
/// volumes in the slice views, markups in 3D and, through the navigation, in the flat view.
class DisplayManager : public QObject
{
  Q_OBJECT
public:
  DisplayManager(ThreeDView* threeD, FlatView* flat, std::array<SliceView*, 3> slices,
                 QObject* parent = nullptr);
  ~DisplayManager() override;

  void setScene(vtkTubularScene* scene);
  /// The flat model shown in the flat view (nullptr: the most recent visible one).
  void setFlatModel(vtkTubularModelNode* flat);
  vtkTubularModelNode* flatModel() const;
  /// Maps RAS surface points to flat coordinates (for markups in the flat view); may be empty.
  void setSurfaceToFlat(std::function<bool(const double ras[3], double flat[2])> mapping);
  /// Colours the flat view by a cell or point array ("" for none).
  bool setOverlay(const std::string& arrayName, std::string& error);
  std::string overlay() const;
  /// The navigation marker in both views (RAS, and its flat point when known).
  void setMarker(const double ras[3], const double* flat);
  /// The flat view's scale at the marker (mm of wall per flat model unit; 0: unknown): the
  /// scale bar says how much smaller or larger than on average the wall there is shown.
  void setMarkerScale(double millimetresPerUnit);
  bool marker(double ras[3]) const;
  vtkTubularVolumeNode* backgroundVolume() const;

private:
  void nodeAdded(vtkTubularNode* node);
  void nodeRemoved(vtkTubularNode* node);
  void nodeModified(vtkTubularNode* node);
  void scheduleUpdate();
  void update();
  struct Private;
  std::unique_ptr<Private> d;
};

} // namespace tubular::workbench
