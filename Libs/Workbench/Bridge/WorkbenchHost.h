#pragma once

// What the running Workbench offers to scripts, without Qt in sight: the Qt application
// implements it, vtkTubularWorkbenchBridge hands it to Python. Views are named "3D", "flat",
// "Red", "Yellow" and "Green"; pixels count from the top-left corner of the view's widget.

#include <string>
#include <vector>

class vtkCamera;
class vtkTubularNode;
class vtkTubularParameterNode;
class vtkTubularScene;

namespace tubular::workbench
{

class Host
{
public:
  virtual ~Host() = default;

  virtual vtkTubularScene* scene() = 0;
  /// kind: "auto", "model", "volume", "labelmap", "markups"; a folder is a DICOM series
  /// (`series` picks one by its UID when the folder holds several; "" = ask, or the largest).
  virtual vtkTubularNode* loadData(const std::string& path, const std::string& kind,
                                   const std::string& series, std::string& error) = 0;
  virtual bool loadScene(const std::string& folder, std::string& error) = 0;
  /// As File > Add Data does (errors in a message box, what was opened framed in 3D).
  virtual void openFile(const std::string& path) = 0;
  virtual bool saveScene(const std::string& folder, std::string& error) = 0;
  virtual bool loadDemo(const std::string& name, std::string& error) = 0;
  virtual bool isModified() = 0;

  virtual std::vector<std::string> moduleNames() = 0;
  virtual std::string currentModule() = 0;
  virtual bool selectModule(const std::string& name, std::string& error) = 0;
  /// Runs a module as its panel's Apply does, and waits. `outputs` may be empty or hold nullptr
  /// for "create new". `results`: the output nodes, the main one first.
  virtual bool runModule(const std::string& name, vtkTubularParameterNode* parameters,
                         const std::vector<vtkTubularNode*>& inputs,
                         const std::vector<vtkTubularNode*>& outputs,
                         std::vector<vtkTubularNode*>& results, std::string& error) = 0;

  virtual std::vector<std::string> layoutNames() = 0;
  virtual std::string currentLayout() = 0;
  /// The window/level preset the slice views show (its name in the toolbar).
  virtual std::string currentWindowLevel() = 0;
  virtual bool setLayout(const std::string& name, std::string& error) = 0;

  /// The widget pixel where a surface point (LPS) is drawn; false when the view does not show it.
  virtual bool displayPositionOf(const std::string& view, const double lps[3], int pixel[2],
                                 std::string& error) = 0;
  /// Where a pixel of a view's widget lies in the main window (for grabbed images).
  virtual bool windowPositionOf(const std::string& view, const int pixel[2], int window[2],
                                std::string& error) = 0;
  virtual bool viewSize(const std::string& view, int size[2], std::string& error) = 0;
  virtual bool click(const std::string& view, int x, int y, std::string& error) = 0;
  virtual bool doubleClick(const std::string& view, int x, int y, std::string& error) = 0;
  /// The views on screen, in the order of the layout's grid.
  virtual std::vector<std::string> visibleViewNames() = 0;
  /// A real key press and release in the view, which gets the keyboard focus first ("3", "w",
  /// "Delete", "Left", "r", ...; "Ctrl+Z" with a modifier).
  virtual bool viewKey(const std::string& view, const std::string& key, std::string& error) = 0;
  /// A real wheel turn of `steps` notches (positive away from the user) at the view's centre,
  /// with Ctrl held when `control`.
  virtual bool viewWheel(const std::string& view, int steps, bool control, std::string& error) = 0;
  virtual vtkCamera* camera(const std::string& view) = 0;
  virtual bool grabWindow(const std::string& path, std::string& error) = 0;
  virtual void processEvents() = 0;

  virtual bool pressButton(const std::string& text, std::string& error) = 0;
  virtual std::string messageBoxText() = 0;
  virtual void closeMessageBoxes() = 0;
  virtual bool isBusy() = 0;
  virtual bool waitForIdle(double seconds) = 0;
  virtual std::string panelStatus() = 0;
  virtual bool setPanelNode(const std::string& slot, vtkTubularNode* node, std::string& error) = 0;
  virtual bool setPanelParameter(const std::string& name, const std::string& value,
                                 std::string& error) = 0;
  virtual std::vector<std::string> dataPanelNames() = 0;
  /// The tooltip of the data panel's row for the node named `name` ("" when there is none).
  virtual std::string dataPanelTooltip(const std::string& name) = 0;
  /// Selects the data panel's row of the node named `name` (as a click on it) and gives the
  /// panel the focus; with `key`, a real key press there afterwards.
  virtual bool selectInDataPanel(const std::string& name, const std::string& key,
                                 std::string& error) = 0;
  /// Types a line into the Python console's input and presses Return (Qt key events).
  virtual void consoleType(const std::string& line) = 0;
  virtual std::string consoleText() = 0;
  /// Types text into the console's input (no Return), or presses a key there ("Tab", "Up",
  /// "Down", "Return"); returns the input line afterwards.
  virtual std::string consoleKeys(const std::string& text, const std::string& key) = 0;

  virtual bool setWindowLevelPreset(const std::string& name, std::string& error) = 0;
  virtual void crosshair(double lps[3]) = 0;
  virtual bool setOverlay(const std::string& arrayName, std::string& error) = 0;
  /// The navigation marker (the last clicked spot), LPS; false when there is none.
  virtual bool marker(double lps[3]) = 0;
  /// The share of the colon wall the endoluminal view has seen so far (0 to 1; -1: no linked
  /// dissection has been navigated).
  virtual double coverage() = 0;
  virtual vtkTubularNode* addFinding(const double lps[3], const std::string& name,
                                     const std::string& note, std::string& error) = 0;
  virtual bool exportFindings(const std::string& path, std::string& error) = 0;
  /// Measures between two surface points (LPS) as the ruler does; returns mm.
  virtual double measure(const double a[3], const double b[3], std::string& error) = 0;
};

} // namespace tubular::workbench
