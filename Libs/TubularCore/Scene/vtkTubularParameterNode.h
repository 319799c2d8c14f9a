#pragma once

#include "Scene/StringMap.h"
#include "Scene/vtkTubularNode.h"

#include <string>
#include <vector>

/// A module's settings as named string values, saved with the scene (Slicer's parameter node).
class vtkTubularParameterNode : public vtkTubularNode
{
public:
  static vtkTubularParameterNode* New();
  vtkTypeMacro(vtkTubularParameterNode, vtkTubularNode);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  const char* GetNodeTagName() override { return "Parameter"; }

  /// The module these settings belong to.
  void SetModuleName(const char* name) { this->SetAttribute("ModuleName", name); }
  const char* GetModuleName() const { return this->GetAttribute("ModuleName"); }

  void SetParameter(const char* name, const char* value);
  /// nullptr when not set.
  const char* GetParameter(const char* name) const;
  bool HasParameter(const char* name) const { return this->GetParameter(name) != nullptr; }
  std::vector<std::string> GetParameterNames() const;

protected:
  vtkTubularParameterNode() = default;
  ~vtkTubularParameterNode() override = default;

private:
  tubular::detail::StringMap Parameters;

  vtkTubularParameterNode(const vtkTubularParameterNode&) = delete;
  void operator=(const vtkTubularParameterNode&) = delete;
};
