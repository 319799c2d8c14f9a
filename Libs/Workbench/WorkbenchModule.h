#pragma once

// The one interface a Workbench module implements (a Qt plugin found at start in the
// qt-loadable-modules folder), and what the application offers it. A module describes its
// panel (inputs, outputs, settings: the names of its parameter node) and makes jobs; the
// application builds the panel, runs the jobs on a worker thread and shows the results.

#include <QString>
#include <QStringList>
#include <QtPlugin>

#include <functional>
#include <memory>
#include <string>
#include <vector>

class QWidget;
class vtkTubularMarkupsNode;
class vtkTubularModelNode;
class vtkTubularNode;
class vtkTubularParameterNode;
class vtkTubularScene;

namespace tubular::workbench
{

/// One run of a module's logic. Made on the GUI thread from copies of the inputs; execute()
/// runs on a worker thread and writes only into nodes outside the scene; commit() puts the
/// results into the scene on the GUI thread. A failed or cancelled run never reaches commit(),
/// so the scene stays as it was.
class Job
{
public:
  virtual ~Job() = default;
  /// Worker thread. False with `error` set (the logic's message).
  virtual bool execute() = 0;
  /// Any thread, while execute() runs: asks the logic to stop.
  virtual void cancel() = 0;
  /// GUI thread, after a successful execute(): fills the given output nodes or adds new ones;
  /// returns the output nodes, the main one first. It cannot fail: execute() has read and
  /// checked everything.
  virtual std::vector<vtkTubularNode*> commit(vtkTubularScene* scene) = 0;

  std::string error;
  std::string report;
  /// After a successful execute(): what the user should know about the result (shown after
  /// "Completed" in the panel), e.g. where a map is not to scale.
  std::string warning;
  /// Set by the application before execute(); call it from execute() (any thread).
  std::function<void(double fraction, const std::string& text)> progress;
};

/// A node selector of a panel. `types`: scene-file tags ("Model", "Volume", "LabelMap",
/// "Markups", "ShapeModel", ...) separated by '|'.
struct Slot
{
  QString label;
  QString types;
  bool optional = false;
};

/// A setting of a panel: one value on the module's parameter node.
struct Setting
{
  QString name;  // the parameter node's name
  QString label; // shown
  enum class Kind
  {
    Choice,
    Boolean,
    Number,
    Integer,
    Text,
    Point // three numbers (RAS); a "Pick" button takes them from a click in a view
  } kind = Kind::Text;
  QStringList choices;
  QString defaultValue;
  double minimum = -1e9;
  double maximum = 1e9;
  int decimals = 2;
  QString tooltip;
  /// The collapsible section it sits in ("" = "Parameters"); advanced sections start collapsed.
  QString group;
  bool advanced = false;
};

struct Description
{
  QString help;
  QString acknowledgement;
  std::vector<Slot> inputs;
  std::vector<Slot> outputs;
  std::vector<Setting> settings;
};

/// Links the flat view and the 3D view, provided by the module that made the flat view.
struct NavigationResult
{
  double surface[3] = {0, 0, 0}; // RAS
  double flat[2] = {0, 0};       // flat model coordinates
  double position[3] = {0, 0, 0};
  double focalPoint[3] = {0, 0, 0};
  double viewUp[3] = {0, 0, 1};
  double viewAngle = 60.0;
  bool fallback = false;
  /// mm of wall per flat model unit at the spot (0: unknown): the flat view's local scale.
  double localScale = 0.0;
};

class Navigator
{
public:
  virtual ~Navigator() = default;
  /// From a point of the flat model's plane (its own coordinates).
  virtual bool fromFlat(double x, double y, NavigationResult& result, std::string& error) = 0;
  /// From a point on (or near) the 3D surface, RAS.
  virtual bool fromSurface(const double ras[3], NavigationResult& result, std::string& error) = 0;
  /// Coverage: counts the wall a camera (the result's position, focal point, view up and angle;
  /// a view `aspect` times as wide as high) sees as seen; returns the share seen so far (0 to
  /// 1), or a negative number when the navigator does not count.
  virtual double markSeen(const NavigationResult& camera, double aspect)
  {
    (void)camera;
    (void)aspect;
    return -1.0;
  }
};

/// What the application offers to modules.
class Context
{
public:
  virtual ~Context() = default;
  virtual vtkTubularScene* scene() = 0;
  /// Shows `flat` in the flat view, linked to `surface` in 3D through `navigator` (owned by the
  /// module; nullptr unlinks). Switches a 3D-only layout to "3D + flat".
  virtual void showDissection(vtkTubularModelNode* flat, vtkTubularModelNode* surface,
                              Navigator* navigator) = 0;
  /// Shows a model in the 3D view and frames it.
  virtual void frameModel(vtkTubularModelNode* model) = 0;
  virtual void requestRender() = 0;
  /// Brings the marker, the 3D camera (through the linked dissection, else its focal point)
  /// and the slices to a surface point (RAS), as choosing a finding does; `what` goes to the
  /// status bar.
  virtual void goToSurfacePoint(const double ras[3], const QString& what) = 0;
  /// Adds a finding (to the findings list) at a surface point (RAS).
  virtual void addFindingAt(const double ras[3], const std::string& name,
                            const std::string& note) = 0;
};

class Module
{
public:
  virtual ~Module() = default;
  /// The name scripts use (runModule, selectModule) and the selector shows.
  virtual QString name() const = 0;
  virtual QString category() const { return QStringLiteral("TubularShape"); }
  virtual Description description() const = 0;
  /// Called once after loading.
  virtual void setup(Context* context) { this->context_ = context; }
  /// A job for `parameters` (read now; later edits do not reach it), input nodes and output
  /// nodes (nullptr: new). nullptr with `error` when the nodes do not fit the module.
  virtual std::unique_ptr<Job> createJob(vtkTubularParameterNode* parameters,
                                         const std::vector<vtkTubularNode*>& inputs,
                                         const std::vector<vtkTubularNode*>& outputs,
                                         std::string& error) = 0;
  /// After a successful commit (GUI thread).
  virtual void afterRun(const std::vector<vtkTubularNode*>& outputs) { (void)outputs; }
  /// Called after a scene was loaded (its nodes are in context()->scene()): a module links
  /// again what it linked when the scene was saved, e.g. a dissection to the views.
  virtual void sceneLoaded() {}
  /// Widgets below the generic panel (the module owns their behaviour); nullptr for none.
  virtual QWidget* createExtraPanel(QWidget* parent)
  {
    (void)parent;
    return nullptr;
  }
  /// Sets a value that belongs to the extra panel (for scripts); false when unknown.
  virtual bool setExtraParameter(const QString& name, const QString& value)
  {
    (void)name;
    (void)value;
    return false;
  }

protected:
  Context* context_ = nullptr;
};

} // namespace tubular::workbench

#define TubularWorkbenchModule_iid "org.tubularshape.Workbench.Module/1.0"
Q_DECLARE_INTERFACE(tubular::workbench::Module, TubularWorkbenchModule_iid)
