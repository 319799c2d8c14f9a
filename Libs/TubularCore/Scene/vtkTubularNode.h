#pragma once

#include "Scene/StringMap.h"

#include <vtkObject.h>

#include <string>
#include <vector>

class vtkTubularScene;

/// Base of every scene node: a unique ID (given by the scene), a name, string attributes
/// (named "ModuleName.Attribute" by convention) and references to other nodes by role.
/// Changes invoke vtkCommand::ModifiedEvent.
class vtkTubularNode : public vtkObject
{
public:
  vtkTypeMacro(vtkTubularNode, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The element name of the node in a scene file ("Model", "Parameter", ...).
  virtual const char* GetNodeTagName() = 0;

  const char* GetID() const { return this->ID.c_str(); }
  const char* GetName() const { return this->Name.c_str(); }
  void SetName(const char* name);

  void SetAttribute(const char* name, const char* value);
  /// nullptr when the attribute is not set.
  const char* GetAttribute(const char* name) const;
  std::vector<std::string> GetAttributeNames() const;

  /// Sets (or, with nullptr, removes) the node referenced under `role`.
  void SetNodeReferenceID(const char* role, const char* id);
  const char* GetNodeReferenceID(const char* role) const;
  std::vector<std::string> GetNodeReferenceRoles() const;
  /// The referenced node, looked up in the scene; nullptr when absent.
  vtkTubularNode* GetNodeReference(const char* role) const;

  vtkTubularScene* GetScene() const { return this->Scene; }

protected:
  vtkTubularNode() = default;
  ~vtkTubularNode() override = default;

private:
  friend class vtkTubularScene;
  void SetSceneAndID(vtkTubularScene* scene, const std::string& id);

  vtkTubularScene* Scene = nullptr; // not owned: the scene owns its nodes
  std::string ID;
  std::string Name;
  tubular::detail::StringMap Attributes;
  tubular::detail::StringMap References;

  vtkTubularNode(const vtkTubularNode&) = delete;
  void operator=(const vtkTubularNode&) = delete;
};
