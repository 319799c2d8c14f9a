#pragma once

#include "Scene/vtkTubularNode.h"

#include <vtkCommand.h>
#include <vtkObject.h>
#include <vtkSmartPointer.h>

#include <functional>
#include <map>
#include <string>
#include <vector>

/// Owns the nodes. Gives each added node a unique ID ("<Class><n>", as Slicer does) and tells
/// observers when a node is added or removed (the node is the call data). Removing a node
/// clears the references other nodes hold to it.
class vtkTubularScene : public vtkObject
{
public:
  static vtkTubularScene* New();
  vtkTypeMacro(vtkTubularScene, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum SceneEvents
  {
    NodeAddedEvent = vtkCommand::UserEvent + 100,
    NodeRemovedEvent,
  };

  /// Adds the node (the scene keeps a reference) and returns it. A node already in a scene is
  /// returned unchanged.
  vtkTubularNode* AddNode(vtkTubularNode* node);
  void RemoveNode(vtkTubularNode* node);

  int GetNumberOfNodes() const { return static_cast<int>(this->Nodes.size()); }
  vtkTubularNode* GetNthNode(int n) const;
  vtkTubularNode* GetNodeByID(const char* id) const;
  /// The first node with this name, or nullptr.
  vtkTubularNode* GetFirstNodeByName(const char* name) const;

protected:
  vtkTubularScene() = default;
  ~vtkTubularScene() override;

private:
  vtkTubularNode* FindNode(const std::function<bool(vtkTubularNode*)>& matches) const;

  std::vector<vtkSmartPointer<vtkTubularNode>> Nodes;
  std::map<std::string, int> NextIndex;

  vtkTubularScene(const vtkTubularScene&) = delete;
  void operator=(const vtkTubularScene&) = delete;
};
