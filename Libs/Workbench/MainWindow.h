#pragma once

// The Workbench's main window, in the shape of Slicer's: the module panel on the left, the view
// layout in the centre, the data panel and findings on the right, the Python console at the
// bottom. It is also the Host that scripts drive and the Context that modules use.

#include "WorkbenchHost.h"
#include "WorkbenchModule.h"

#include <QMainWindow>
#include <QPointer>
#include <QStringList>

#include <vtkSmartPointer.h>

#include <array>
#include <functional>
#include <memory>
#include <vector>

class QComboBox;
class QDockWidget;
class QLabel;
class QMenu;
class QMessageBox;
class QPluginLoader;
class QScrollArea;
class QStackedWidget;
class QTableWidget;
class QTreeWidget;
class QWidget;
class vtkTubularMarkupsNode;
class vtkTubularScene;
class vtkTubularWorkbenchBridge;

namespace tubular::workbench
{

class DisplayManager;
class FlatView;
class JobRunner;
class ModulePanel;
class PythonConsole;
class RenderView;
class ViewLayout;
class SliceView;
class ThreeDView;

struct Options
{
  QString modulesPath; // qt-loadable-modules
  QString cliPath;     // cli-modules
  QString pythonPath;  // the folder holding the tubularshape package
  QString script;
  QStringList scriptArguments;
  bool exitAfterScript = false;
  bool exitAfterStartup = false;
  bool testing = false; // no questions on close, no recent-files settings written
  bool noPython = false;
  QStringList files; // loaded at start
};

class MainWindow : public QMainWindow, public Host, public Context
{
  Q_OBJECT
public:
  explicit MainWindow(const Options& options);
  ~MainWindow() override;

  /// After the window is shown: Python, the files to load, the script. Emits startupDone.
  void startUp();
  int exitStatus() const { return exitStatus_; }
  /// Seconds from the flat-view click to the moved camera (before the frame), last click.
  double lastNavigationSeconds() const { return lastNavigation_; }
  ThreeDView* threeDView() const { return threeD_; }
  FlatView* flatView() const { return flat_; }

  // Host
  vtkTubularScene* scene() override;
  vtkTubularNode* loadData(const std::string& path, const std::string& kind,
                           const std::string& series, std::string& error) override;
  bool loadScene(const std::string& folder, std::string& error) override;
  bool saveScene(const std::string& folder, std::string& error) override;
  bool loadDemo(const std::string& name, std::string& error) override;
  bool isModified() override { return modified_; }
  std::vector<std::string> moduleNames() override;
  std::string currentModule() override;
  bool selectModule(const std::string& name, std::string& error) override;
  bool runModule(const std::string& name, vtkTubularParameterNode* parameters,
                 const std::vector<vtkTubularNode*>& inputs,
                 const std::vector<vtkTubularNode*>& outputs, std::vector<vtkTubularNode*>& results,
                 std::string& error) override;
  std::vector<std::string> layoutNames() override;
  std::string currentLayout() override;
  std::string currentWindowLevel() override;
  bool setLayout(const std::string& name, std::string& error) override;
  bool displayPositionOf(const std::string& view, const double lps[3], int pixel[2],
                         std::string& error) override;
  bool windowPositionOf(const std::string& view, const int pixel[2], int window[2],
                        std::string& error) override;
  bool viewSize(const std::string& view, int size[2], std::string& error) override;
  bool click(const std::string& view, int x, int y, std::string& error) override;
  bool doubleClick(const std::string& view, int x, int y, std::string& error) override;
  std::vector<std::string> visibleViewNames() override;
  bool viewKey(const std::string& view, const std::string& key, std::string& error) override;
  bool viewWheel(const std::string& view, int steps, bool control, std::string& error) override;
  bool selectInDataPanel(const std::string& name, const std::string& key,
                         std::string& error) override;
  std::string dataPanelTooltip(const std::string& name) override;
  void openFile(const std::string& path) override;
  /// Frames everything shown in the 3D view (the View menu's "Centre 3D view", key C in it).
  void centreView();
  /// Flies the endoluminal view `millimetres` along the colon (negative: back towards the first
  /// end) from the last spot navigated to, at its angle; the marker and slices follow. False,
  /// with the reason in the status bar, without a linked dissection or a spot, or at an end.
  bool fly(double millimetres);
  vtkCamera* camera(const std::string& view) override;
  bool grabWindow(const std::string& path, std::string& error) override;
  void processEvents() override;
  bool pressButton(const std::string& text, std::string& error) override;
  std::string messageBoxText() override;
  void closeMessageBoxes() override;
  bool isBusy() override;
  bool waitForIdle(double seconds) override;
  std::string panelStatus() override;
  bool setPanelNode(const std::string& slot, vtkTubularNode* node, std::string& error) override;
  bool setPanelParameter(const std::string& name, const std::string& value,
                         std::string& error) override;
  std::vector<std::string> dataPanelNames() override;
  void consoleType(const std::string& line) override;
  std::string consoleText() override;
  std::string consoleKeys(const std::string& text, const std::string& key) override;
  bool setWindowLevelPreset(const std::string& name, std::string& error) override;
  void crosshair(double lps[3]) override;
  bool setOverlay(const std::string& arrayName, std::string& error) override;
  bool marker(double lps[3]) override;
  double coverage() override { return coverage_; }
  vtkTubularNode* addFinding(const double lps[3], const std::string& name, const std::string& note,
                             std::string& error) override;
  bool exportFindings(const std::string& path, std::string& error) override;
  double measure(const double a[3], const double b[3], std::string& error) override;

  // Context
  void showDissection(vtkTubularModelNode* flat, vtkTubularModelNode* surface,
                      Navigator* navigator) override;
  void frameModel(vtkTubularModelNode* model) override;
  void goToSurfacePoint(const double ras[3], const QString& what) override;
  void addFindingAt(const double ras[3], const std::string& name, const std::string& note) override;
  void requestRender() override;

  void renderAll();

signals:
  void startupDone();

protected:
  void closeEvent(QCloseEvent* event) override;
  void dragEnterEvent(QDragEnterEvent* event) override;
  void dropEvent(QDropEvent* event) override;

private:
  struct LoadedModule
  {
    Module* module = nullptr;
    std::unique_ptr<Module> owned; // CLI modules
    QPluginLoader* loader = nullptr;
    ModulePanel* panel = nullptr;
    QScrollArea* area = nullptr;
    bool cli = false;
  };
  void buildViews();
  void buildMenus();
  void buildDocks();
  void loadModules();
  void addModule(LoadedModule module);
  LoadedModule* findModule(const QString& name);
  ModulePanel* currentPanel() const;
  RenderView* view(const std::string& name) const;
  /// The view named `name` (and on screen when `onScreen`), or nullptr with `error`.
  RenderView* shownView(const std::string& name, bool onScreen, std::string& error) const;
  void applyLayout(const QString& name);
  /// The reading as it is (layout, cameras of the 3D and flat views, window/level, crosshair)
  /// onto the scene's view-state parameter node, before a save; and back after a load.
  void storeViewState();
  void restoreViewState();
  /// Shows `view` alone in the view area, or the layout as it was when a view is alone.
  void toggleMaximized(RenderView* view);
  /// Goes to finding `row` of the findings list: the marker, the 3D camera (through the
  /// dissection when one is linked) and the slices come to it.
  void goToFinding(int row);
  /// The 3D camera as a navigation answer places it.
  void lookAt(const NavigationResult& result);
  /// The crosshair and every slice view, centred, at a spot.
  void slicesTo(const double ras[3]);
  /// A real left click (or double-click) in a shown view, for scripts.
  bool mouseInView(const std::string& name, int x, int y, bool twice, std::string& error);
  void observeScene();
  void sceneChanged();
  void setModified(bool modified);
  void refreshDataPanel();
  void refreshFindings();
  void showError(const QString& title, const QString& text);
  void addRecent(const QString& path);
  void rebuildRecentMenu();
  void openFiles(const QStringList& paths);
  bool askToSave();
  void onFlatClicked(int x, int y);
  void on3DClicked(int x, int y);
  void onSliceClicked(SliceView* view, int x, int y);
  void surfacePointChosen(const double ras[3], bool fromFlat, const NavigationResult* result);
  void setCrosshairRas(const double ras[3]);
  vtkTubularMarkupsNode* findingsNode(bool create);
  bool flatFromSurface(const double ras[3], double flat[2]);

  Options options_;
  vtkSmartPointer<vtkTubularScene> scene_;
  vtkSmartPointer<vtkTubularWorkbenchBridge> bridge_;
  ThreeDView* threeD_ = nullptr;
  FlatView* flat_ = nullptr;
  std::array<SliceView*, 3> slices_{};
  DisplayManager* display_ = nullptr;
  ViewLayout* viewLayout_ = nullptr;
  QString layout_;
  /// The views' places in the grid before one was maximized (empty when none is).
  JobRunner* runner_ = nullptr;
  std::vector<LoadedModule> modules_;
  QComboBox* moduleSelector_ = nullptr;
  QStackedWidget* panels_ = nullptr;
  QTreeWidget* data_ = nullptr;
  QTableWidget* findings_ = nullptr;
  PythonConsole* console_ = nullptr;
  QDockWidget* consoleDock_ = nullptr;
  QMenu* recentMenu_ = nullptr;
  QComboBox* windowLevel_ = nullptr;
  QAction* ruler_ = nullptr;
  QLabel* probe_ = nullptr;
  QList<QPointer<QMessageBox>> messageBoxes_;
  QStringList problems_;

  Navigator* navigator_ = nullptr;
  vtkTubularModelNode* navigationFlat_ = nullptr;
  vtkTubularModelNode* navigationSurface_ = nullptr;
  std::function<void(const double ras[3])> pendingPoint_;
  std::vector<std::array<double, 3>> rulerPoints_;
  double crosshair_[3] = {0, 0, 0};
  bool modified_ = false;
  bool refreshing_ = false;
  bool refreshPending_ = false;
  bool framed3D_ = false;
  int exitStatus_ = 0;
  double lastNavigation_ = 0.0;
  // The flat point of the last navigation (the fly-through starts there) and the wall's scale
  // there (mm per flat unit along the colon).
  bool haveFlyPoint_ = false;
  // The share of the wall the endoluminal view has seen (-1: not counted yet).
  double coverage_ = -1.0;
  void countSeen(const NavigationResult& result);
  double flyPoint_[2] = {0.0, 0.0};
  double flyScale_ = 1.0;
  int rulerCount_ = 0;
  struct Observers;
  std::unique_ptr<Observers> observers_;
};

} // namespace tubular::workbench
