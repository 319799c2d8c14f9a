#pragma once

// Pieces the modules' jobs share: copies of nodes for the worker thread, the logic's progress
// events forwarded, and the results put into the scene (into the chosen output node, or a new
// one).

#include "WorkbenchModule.h"

#include "Scene/vtkTubularMarkupsNode.h"
#include "Scene/vtkTubularModelNode.h"
#include "Scene/vtkTubularParameterNode.h"
#include "Scene/vtkTubularScene.h"

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkWeakPointer.h>

#include <functional>
#include <string>
#include <vector>

namespace tubular::workbench
{

/// The first input as a node of type T that holds data (`hasData`), or nullptr with `error`
/// saying what the module wants.
template <class T, class HasData>
T* firstInput(const std::vector<vtkTubularNode*>& inputs, HasData hasData, const std::string& what,
              std::string& error)
{
  T* input = T::SafeDownCast(inputs.empty() ? nullptr : inputs[0]);
  if (!input || !hasData(input))
  {
    error = what;
    return nullptr;
  }
  return input;
}

/// A parameter node outside the scene with the same settings.
inline vtkSmartPointer<vtkTubularParameterNode> copyParameters(vtkTubularParameterNode* from)
{
  auto copy = vtkSmartPointer<vtkTubularParameterNode>::New();
  if (from)
  {
    for (const std::string& name : from->GetParameterNames())
    {
      copy->SetParameter(name.c_str(), from->GetParameter(name.c_str()));
    }
    if (from->GetModuleName())
    {
      copy->SetModuleName(from->GetModuleName());
    }
  }
  return copy;
}

inline void copyAttributes(vtkTubularNode* from, vtkTubularNode* to)
{
  for (const std::string& name : from->GetAttributeNames())
  {
    to->SetAttribute(name.c_str(), from->GetAttribute(name.c_str()));
  }
}

/// A model node outside the scene holding a deep copy of `from`'s surface (its name and
/// attributes too), for a worker thread to read while the views draw the original.
inline vtkSmartPointer<vtkTubularModelNode> copyModel(vtkTubularModelNode* from)
{
  auto copy = vtkSmartPointer<vtkTubularModelNode>::New();
  copy->SetName(from->GetName());
  copyAttributes(from, copy);
  vtkNew<vtkPolyData> surface;
  if (from->GetPolyData())
  {
    surface->DeepCopy(from->GetPolyData());
  }
  copy->SetAndObservePolyData(surface);
  return copy;
}

/// Puts a detached result into the scene: into `target` when it is a node of the scene (its
/// surface and attributes replaced), else as a new node named `name`.
inline vtkTubularModelNode* commitModel(vtkTubularScene* scene, vtkTubularModelNode* result,
                                        vtkTubularModelNode* target, const std::string& name)
{
  if (target && target->GetScene() == scene)
  {
    copyAttributes(result, target);
    target->SetAndObservePolyData(result->GetPolyData());
    return target;
  }
  result->SetName(name.c_str());
  scene->AddNode(result);
  return result;
}

inline vtkTubularMarkupsNode* commitMarkups(vtkTubularScene* scene, vtkTubularMarkupsNode* result,
                                            vtkTubularMarkupsNode* target, const std::string& name)
{
  if (target && target->GetScene() == scene)
  {
    copyAttributes(result, target);
    target->SetMarkupType(result->GetMarkupType());
    target->RemoveAllControlPoints();
    for (int i = 0; i < result->GetNumberOfControlPoints(); ++i)
    {
      double p[3];
      result->GetNthControlPointPosition(i, p);
      const int added =
          target->AddControlPoint(p[0], p[1], p[2], result->GetNthControlPointLabel(i));
      target->SetNthControlPointDescription(added, result->GetNthControlPointDescription(i));
    }
    return target;
  }
  result->SetName(name.c_str());
  scene->AddNode(result);
  return result;
}

/// Sets a reference to `id` when that node is still in the scene (it may have been deleted while
/// the job ran; a reference to a missing node would make the saved scene unreadable).
inline void referenceIfPresent(vtkTubularScene* scene, vtkTubularNode* node, const char* role,
                               const std::string& id)
{
  if (scene->GetNodeByID(id.c_str()))
  {
    node->SetNodeReferenceID(role, id.c_str());
  }
}

/// A job around one logic object: `run` on the worker thread (returns the logic's success),
/// `finish` on the GUI thread. The logic's progress events feed the progress bar; cancel()
/// calls the logic's Cancel().
template <class Logic>
class LogicJob : public Job
{
public:
  LogicJob() : logic(vtkSmartPointer<Logic>::New())
  {
    observer->SetClientData(this);
    observer->SetCallback(
        [](vtkObject*, unsigned long, void* client, void* data)
        {
          auto* self = static_cast<LogicJob*>(client);
          if (self->progress && data)
          {
            self->progress(*static_cast<double*>(data), self->logic->GetProgressText());
          }
        });
    logic->AddObserver(vtkCommand::ProgressEvent, observer);
  }
  bool execute() override
  {
    const bool ok = run(logic.Get());
    if (!ok)
    {
      error = logic->GetErrorMessage();
    }
    else if (warningOf)
    {
      warning = warningOf(logic.Get());
    }
    return ok;
  }
  void cancel() override { logic->Cancel(); }
  std::vector<vtkTubularNode*> commit(vtkTubularScene* scene) override { return finish(scene); }

  vtkSmartPointer<Logic> logic;
  std::function<bool(Logic*)> run;
  /// Optional: the logic's warning about a successful result.
  std::function<std::string(Logic*)> warningOf;
  std::function<std::vector<vtkTubularNode*>(vtkTubularScene*)> finish;

private:
  vtkNew<vtkCallbackCommand> observer;
};

} // namespace tubular::workbench
