#include "vtkTubularWorkbenchBridge.h"

#include "WorkbenchHost.h"

#include "Scene/vtkTubularNode.h"
#include "Scene/vtkTubularScene.h"

#include <vtkCamera.h>
#include <vtkCollection.h>
#include <vtkObjectFactory.h>

vtkStandardNewMacro(vtkTubularWorkbenchBridge);

namespace
{
std::string joined(const std::vector<std::string>& names)
{
  std::string text;
  for (const std::string& name : names)
  {
    text += (text.empty() ? "" : "\n") + name;
  }
  return text;
}

std::string textOf(const char* value)
{
  return value ? value : "";
}
} // namespace

void vtkTubularWorkbenchBridge::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Host: " << (this->Host ? "attached" : "none") << "\n";
}

bool vtkTubularWorkbenchBridge::NoHost()
{
  if (this->Host)
  {
    this->ErrorMessage.clear();
    return false;
  }
  this->ErrorMessage = "not running inside TubularWorkbench";
  return true;
}

vtkTubularScene* vtkTubularWorkbenchBridge::GetScene()
{
  return this->NoHost() ? nullptr : this->Host->scene();
}

void vtkTubularWorkbenchBridge::OpenFile(const char* path)
{
  if (!this->NoHost())
  {
    this->Host->openFile(textOf(path));
  }
}

vtkTubularNode* vtkTubularWorkbenchBridge::LoadData(const char* path, const char* kind,
                                                    const char* series)
{
  if (this->NoHost())
  {
    return nullptr;
  }
  const std::string k = textOf(kind);
  return this->Host->loadData(textOf(path), k.empty() ? "auto" : k, textOf(series),
                              this->ErrorMessage);
}

bool vtkTubularWorkbenchBridge::LoadScene(const char* folder)
{
  return !this->NoHost() && this->Host->loadScene(textOf(folder), this->ErrorMessage);
}

bool vtkTubularWorkbenchBridge::SaveScene(const char* folder)
{
  return !this->NoHost() && this->Host->saveScene(textOf(folder), this->ErrorMessage);
}

bool vtkTubularWorkbenchBridge::LoadDemo(const char* name)
{
  return !this->NoHost() && this->Host->loadDemo(textOf(name), this->ErrorMessage);
}

bool vtkTubularWorkbenchBridge::IsSceneModified()
{
  return !this->NoHost() && this->Host->isModified();
}

std::string vtkTubularWorkbenchBridge::GetModuleNames()
{
  return this->NoHost() ? std::string() : joined(this->Host->moduleNames());
}

std::string vtkTubularWorkbenchBridge::GetCurrentModule()
{
  return this->NoHost() ? std::string() : this->Host->currentModule();
}

bool vtkTubularWorkbenchBridge::SelectModule(const char* name)
{
  return !this->NoHost() && this->Host->selectModule(textOf(name), this->ErrorMessage);
}

vtkCollection* vtkTubularWorkbenchBridge::RunModule(const char* name,
                                                    vtkTubularParameterNode* parameters,
                                                    vtkCollection* inputs, vtkCollection* outputs)
{
  if (this->NoHost())
  {
    return nullptr;
  }
  const auto nodesOf = [](vtkCollection* collection)
  {
    std::vector<vtkTubularNode*> nodes;
    for (int i = 0; collection && i < collection->GetNumberOfItems(); ++i)
    {
      nodes.push_back(vtkTubularNode::SafeDownCast(collection->GetItemAsObject(i)));
    }
    return nodes;
  };
  std::vector<vtkTubularNode*> results;
  if (!this->Host->runModule(textOf(name), parameters, nodesOf(inputs), nodesOf(outputs), results,
                             this->ErrorMessage))
  {
    return nullptr;
  }
  this->Results = vtkSmartPointer<vtkCollection>::New();
  for (vtkTubularNode* node : results)
  {
    this->Results->AddItem(node);
  }
  return this->Results;
}

std::string vtkTubularWorkbenchBridge::GetLayoutNames()
{
  return this->NoHost() ? std::string() : joined(this->Host->layoutNames());
}

std::string vtkTubularWorkbenchBridge::GetCurrentLayout()
{
  return this->NoHost() ? std::string() : this->Host->currentLayout();
}

std::string vtkTubularWorkbenchBridge::GetCurrentWindowLevel()
{
  return this->NoHost() ? std::string() : this->Host->currentWindowLevel();
}

bool vtkTubularWorkbenchBridge::SetLayout(const char* name)
{
  return !this->NoHost() && this->Host->setLayout(textOf(name), this->ErrorMessage);
}

bool vtkTubularWorkbenchBridge::DisplayPositionOf(const char* view, const double lps[3],
                                                  int pixel[2])
{
  return !this->NoHost() &&
         this->Host->displayPositionOf(textOf(view), lps, pixel, this->ErrorMessage);
}

bool vtkTubularWorkbenchBridge::WindowPositionOf(const char* view, const int pixel[2],
                                                 int window[2])
{
  return !this->NoHost() &&
         this->Host->windowPositionOf(textOf(view), pixel, window, this->ErrorMessage);
}

bool vtkTubularWorkbenchBridge::GetViewSize(const char* view, int size[2])
{
  return !this->NoHost() && this->Host->viewSize(textOf(view), size, this->ErrorMessage);
}

bool vtkTubularWorkbenchBridge::Click(const char* view, int x, int y)
{
  return !this->NoHost() && this->Host->click(textOf(view), x, y, this->ErrorMessage);
}

bool vtkTubularWorkbenchBridge::DoubleClick(const char* view, int x, int y)
{
  return !this->NoHost() && this->Host->doubleClick(textOf(view), x, y, this->ErrorMessage);
}

std::string vtkTubularWorkbenchBridge::GetVisibleViewNames()
{
  return this->NoHost() ? std::string() : joined(this->Host->visibleViewNames());
}

std::string vtkTubularWorkbenchBridge::GetDataPanelTooltip(const char* name)
{
  return this->NoHost() ? std::string() : this->Host->dataPanelTooltip(textOf(name));
}

bool vtkTubularWorkbenchBridge::SelectInDataPanel(const char* name, const char* key)
{
  return !this->NoHost() &&
         this->Host->selectInDataPanel(textOf(name), textOf(key), this->ErrorMessage);
}

bool vtkTubularWorkbenchBridge::ViewWheel(const char* view, int steps, bool control)
{
  return !this->NoHost() && this->Host->viewWheel(textOf(view), steps, control, this->ErrorMessage);
}

bool vtkTubularWorkbenchBridge::ViewKey(const char* view, const char* key)
{
  return !this->NoHost() && this->Host->viewKey(textOf(view), textOf(key), this->ErrorMessage);
}

vtkCamera* vtkTubularWorkbenchBridge::GetCamera(const char* view)
{
  if (this->NoHost())
  {
    return nullptr;
  }
  vtkCamera* camera = this->Host->camera(textOf(view));
  if (!camera)
  {
    this->ErrorMessage = "no view named '" + textOf(view) + "'";
  }
  return camera;
}

bool vtkTubularWorkbenchBridge::GrabWindow(const char* path)
{
  return !this->NoHost() && this->Host->grabWindow(textOf(path), this->ErrorMessage);
}

void vtkTubularWorkbenchBridge::ProcessEvents()
{
  if (!this->NoHost())
  {
    this->Host->processEvents();
  }
}

bool vtkTubularWorkbenchBridge::PressButton(const char* text)
{
  return !this->NoHost() && this->Host->pressButton(textOf(text), this->ErrorMessage);
}

std::string vtkTubularWorkbenchBridge::GetMessageBoxText()
{
  return this->NoHost() ? std::string() : this->Host->messageBoxText();
}

void vtkTubularWorkbenchBridge::CloseMessageBoxes()
{
  if (!this->NoHost())
  {
    this->Host->closeMessageBoxes();
  }
}

bool vtkTubularWorkbenchBridge::IsBusy()
{
  return !this->NoHost() && this->Host->isBusy();
}

bool vtkTubularWorkbenchBridge::WaitForIdle(double seconds)
{
  if (this->NoHost())
  {
    return false;
  }
  if (!this->Host->waitForIdle(seconds))
  {
    this->ErrorMessage = "the module was still running after " + std::to_string(seconds) + " s";
    return false;
  }
  return true;
}

std::string vtkTubularWorkbenchBridge::GetPanelStatus()
{
  return this->NoHost() ? std::string() : this->Host->panelStatus();
}

bool vtkTubularWorkbenchBridge::SetPanelNode(const char* slot, vtkTubularNode* node)
{
  return !this->NoHost() && this->Host->setPanelNode(textOf(slot), node, this->ErrorMessage);
}

bool vtkTubularWorkbenchBridge::SetPanelParameter(const char* name, const char* value)
{
  return !this->NoHost() &&
         this->Host->setPanelParameter(textOf(name), textOf(value), this->ErrorMessage);
}

std::string vtkTubularWorkbenchBridge::GetDataPanelNames()
{
  return this->NoHost() ? std::string() : joined(this->Host->dataPanelNames());
}

void vtkTubularWorkbenchBridge::ConsoleType(const char* line)
{
  if (!this->NoHost())
  {
    this->Host->consoleType(textOf(line));
  }
}

std::string vtkTubularWorkbenchBridge::ConsoleKeys(const char* text, const char* key)
{
  return this->NoHost() ? std::string() : this->Host->consoleKeys(textOf(text), textOf(key));
}

std::string vtkTubularWorkbenchBridge::GetConsoleText()
{
  return this->NoHost() ? std::string() : this->Host->consoleText();
}

bool vtkTubularWorkbenchBridge::SetWindowLevelPreset(const char* name)
{
  return !this->NoHost() && this->Host->setWindowLevelPreset(textOf(name), this->ErrorMessage);
}

void vtkTubularWorkbenchBridge::GetCrosshair(double lps[3])
{
  lps[0] = lps[1] = lps[2] = 0.0;
  if (!this->NoHost())
  {
    this->Host->crosshair(lps);
  }
}

bool vtkTubularWorkbenchBridge::SetOverlay(const char* arrayName)
{
  return !this->NoHost() && this->Host->setOverlay(textOf(arrayName), this->ErrorMessage);
}

double vtkTubularWorkbenchBridge::GetCoverage()
{
  return this->NoHost() ? -1.0 : this->Host->coverage();
}

bool vtkTubularWorkbenchBridge::GetMarker(double lps[3])
{
  lps[0] = lps[1] = lps[2] = 0.0;
  if (this->NoHost())
  {
    return false;
  }
  if (!this->Host->marker(lps))
  {
    this->ErrorMessage = "no marker has been placed";
    return false;
  }
  return true;
}

vtkTubularNode* vtkTubularWorkbenchBridge::AddFinding(const double lps[3], const char* name,
                                                      const char* note)
{
  return this->NoHost()
             ? nullptr
             : this->Host->addFinding(lps, textOf(name), textOf(note), this->ErrorMessage);
}

bool vtkTubularWorkbenchBridge::ExportFindings(const char* path)
{
  return !this->NoHost() && this->Host->exportFindings(textOf(path), this->ErrorMessage);
}

double vtkTubularWorkbenchBridge::Measure(const double a[3], const double b[3])
{
  return this->NoHost() ? -1.0 : this->Host->measure(a, b, this->ErrorMessage);
}
