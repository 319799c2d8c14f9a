#pragma once

#include "vtkTubularNode.h"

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
class vtkTubularMarkupsNode;
class vtkTubularModelNode;
class vtkTubularVolumeNode;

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
  /// Removes every node.
  void Clear();

  /// Saves the scene to a folder (a scene file and one data file per node; see
  /// SceneStorage.h). Returns false, with GetErrorMessage(), on failure; the previous content
  /// of the folder is then intact.
  bool Save(const char* folder);
  /// Replaces the scene's nodes by those of a saved scene folder. Returns false, with
  /// GetErrorMessage(), on failure; the scene is then unchanged.
  bool Load(const char* folder);
  /// Reads a surface file (.vtk .vtp .stl .ply .obj) into a new model node added to the scene;
  /// nullptr, with GetErrorMessage(), on failure.
  vtkTubularModelNode* AddModelFromFile(const char* path);
  /// Reads a markups file (.mrk.json, or a legacy .fcsv) into a new markups node (RAS) added to
  /// the scene; nullptr, with GetErrorMessage(), on failure.
  vtkTubularMarkupsNode* AddMarkupsFromFile(const char* path);
  /// Reads an image (.nrrd .nii .nii.gz .mha .mhd .dcm, or a folder holding a DICOM series)
  /// into a new volume node, or a label map node when `labelMap` is true, added to the scene;
  /// nullptr, with GetErrorMessage(), on failure.
  /// `seriesUid` picks a series of a DICOM folder (nullptr or "": the largest).
  vtkTubularVolumeNode* AddVolumeFromFile(const char* path, bool labelMap = false,
                                          const char* seriesUid = nullptr);
  /// Writes a node's data to a file in the format of its extension; false on failure.
  bool WriteNodeData(vtkTubularNode* node, const char* path);
  const char* GetErrorMessage() const { return this->ErrorMessage.c_str(); }

  /// Replaces all nodes by `nodes`, keeping their IDs (for loading).
  void
  ReplaceNodes(const std::vector<std::pair<std::string, vtkSmartPointer<vtkTubularNode>>>& nodes);

protected:
  vtkTubularScene() = default;
  ~vtkTubularScene() override;

private:
  vtkTubularNode* FindNode(const std::function<bool(vtkTubularNode*)>& matches) const;

  std::vector<vtkSmartPointer<vtkTubularNode>> Nodes;
  std::map<std::string, int> NextIndex;
  std::string ErrorMessage;

  vtkTubularScene(const vtkTubularScene&) = delete;
  void operator=(const vtkTubularScene&) = delete;
};
