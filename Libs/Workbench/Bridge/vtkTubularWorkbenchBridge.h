#pragma once

#include "TubularWorkbenchBridgeModule.h"

#include <vtkObject.h>
#include <vtkSmartPointer.h>

#include <string>

class vtkCamera;
class vtkCollection;
class vtkTubularNode;
class vtkTubularParameterNode;
class vtkTubularScene;

namespace tubular
{
namespace workbench
{
class Host;
}
} // namespace tubular

/// The running TubularWorkbench as Python sees it (tubularshape.workbench wraps it): every
/// method forwards to the application. Methods that can fail return false or nullptr and leave
/// the reason in GetErrorMessage(). Outside the application (no host) everything fails with
/// "not running inside TubularWorkbench". Points are LPS millimetres; pixels count from the
/// top-left corner of a view's widget.
class TUBULARWORKBENCHBRIDGE_EXPORT vtkTubularWorkbenchBridge : public vtkObject
{
public:
  static vtkTubularWorkbenchBridge* New();
  vtkTypeMacro(vtkTubularWorkbenchBridge, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

#ifndef __VTK_WRAP__
  void SetHost(tubular::workbench::Host* host)
  {
    this->Host = host;
  }
#endif
  bool HasHost() const
  {
    return this->Host != nullptr;
  }

  vtkTubularScene* GetScene();
  vtkTubularNode* LoadData(const char* path, const char* kind, const char* series);
  /// As File > Add Data does: a message box for a bad file, the new data framed in 3D.
  void OpenFile(const char* path);
  bool LoadScene(const char* folder);
  bool SaveScene(const char* folder);
  bool LoadDemo(const char* name);
  bool IsSceneModified();

  /// Names separated by newlines.
  std::string GetModuleNames();
  std::string GetCurrentModule();
  bool SelectModule(const char* name);
  /// `outputs` may be nullptr; returns the output nodes (main first) or nullptr. The collection
  /// is replaced by the next run.
  vtkCollection* RunModule(const char* name, vtkTubularParameterNode* parameters,
                           vtkCollection* inputs, vtkCollection* outputs);

  std::string GetLayoutNames();
  std::string GetCurrentLayout();
  std::string GetCurrentWindowLevel();
  bool SetLayout(const char* name);

  bool DisplayPositionOf(const char* view, const double lps[3], int pixel[2]);
  bool WindowPositionOf(const char* view, const int pixel[2], int window[2]);
  bool GetViewSize(const char* view, int size[2]);
  bool Click(const char* view, int x, int y);
  bool DoubleClick(const char* view, int x, int y);
  /// The views on screen, one name per line.
  std::string GetVisibleViewNames();
  /// A real key press in the view, which gets the focus first (see Host::viewKey).
  bool ViewKey(const char* view, const char* key);
  /// A real wheel turn in the view (see Host::viewWheel).
  bool ViewWheel(const char* view, int steps, bool control);
  /// Selects a node's row in the data panel (focus there) and, when `key` is not empty, presses
  /// it there.
  bool SelectInDataPanel(const char* name, const char* key);
  std::string GetDataPanelTooltip(const char* name);
  vtkCamera* GetCamera(const char* view);
  bool GrabWindow(const char* path);
  void ProcessEvents();

  bool PressButton(const char* text);
  std::string GetMessageBoxText();
  void CloseMessageBoxes();
  bool IsBusy();
  bool WaitForIdle(double seconds);
  std::string GetPanelStatus();
  bool SetPanelNode(const char* slot, vtkTubularNode* node);
  bool SetPanelParameter(const char* name, const char* value);
  std::string GetDataPanelNames();
  void ConsoleType(const char* line);
  std::string GetConsoleText();
  std::string ConsoleKeys(const char* text, const char* key);

  bool SetWindowLevelPreset(const char* name);
  void GetCrosshair(double lps[3]);
  bool SetOverlay(const char* arrayName);
  bool GetMarker(double lps[3]);
  double GetCoverage();
  vtkTubularNode* AddFinding(const double lps[3], const char* name, const char* note);
  bool ExportFindings(const char* path);
  /// The ruler between two points (LPS): adds a Line markups node, returns its length in mm
  /// (negative on failure).
  double Measure(const double a[3], const double b[3]);

  const char* GetErrorMessage() const
  {
    return this->ErrorMessage.c_str();
  }

protected:
  vtkTubularWorkbenchBridge() = default;
  ~vtkTubularWorkbenchBridge() override = default;

private:
  bool NoHost();
  tubular::workbench::Host* Host = nullptr;
  std::string ErrorMessage;
  vtkSmartPointer<vtkCollection> Results; // of the last RunModule

  vtkTubularWorkbenchBridge(const vtkTubularWorkbenchBridge&) = delete;
  void operator=(const vtkTubularWorkbenchBridge&) = delete;
};
