// VirtualDissection's panel in the Workbench: unfolds a colon into the flat view and links the
// flat view with the 3D view through the logic's navigation (a click in one places the marker
// in both and moves the 3D camera to the centreline looking at the spot).

#include "LogicJob.h"
#include "Panels.h"
#include "Scene/vtkTubularScene.h"
#include "WorkbenchModule.h"

#include "vtkVirtualDissectionLogic.h"

#include <QFormLayout>
#include <QLabel>
#include <QObject>
#include <QPushButton>
#include <QVBoxLayout>
#include <QWidget>

namespace tubular::workbench
{

/// The flat view's link to the surface, through the logic's navigation.
class DissectionNavigator : public Navigator
{
public:
  vtkNew<vtkVirtualDissectionLogic> logic;
  // Weak: the user may delete either; the navigation then says so instead of reading freed nodes.
  vtkWeakPointer<vtkTubularModelNode> flat;
  vtkWeakPointer<vtkTubularMarkupsNode> centreline;
  double scale = 1.0;

  bool fromFlat(double x, double y, NavigationResult& result, std::string& error) override
  {
    if (!present(error))
    {
      return false;
    }
    if (!logic->QueryParameter(flat, centreline, x / scale, y / scale))
    {
      error = logic->GetErrorMessage();
      return false;
    }
    fill(result);
    return true;
  }
  double markSeen(const NavigationResult& camera, double aspect) override
  {
    std::string error;
    return present(error) ? logic->MarkSeen(camera.position, camera.focalPoint, camera.viewUp,
                                            camera.viewAngle, aspect)
                          : -1.0;
  }
  bool fromSurface(const double ras[3], NavigationResult& result, std::string& error) override
  {
    if (!present(error))
    {
      return false;
    }
    if (!logic->QueryPoint(flat, centreline, 256, 0, ras))
    {
      error = logic->GetErrorMessage();
      return false;
    }
    fill(result);
    return true;
  }

private:
  bool present(std::string& error) const
  {
    if (!flat || !centreline || !flat->GetScene() || !centreline->GetScene())
    {
      error = "the dissection's flat model or centreline was deleted; run VirtualDissection again";
      return false;
    }
    return true;
  }
  void fill(NavigationResult& result)
  {
    logic->GetSurfacePoint(result.surface);
    double parameter[2];
    logic->GetParameter(parameter);
    result.flat[0] = parameter[0] * scale;
    result.flat[1] = parameter[1] * scale;
    logic->GetCameraPosition(result.position);
    logic->GetCameraFocalPoint(result.focalPoint);
    logic->GetCameraViewUp(result.viewUp);
    result.viewAngle = logic->GetCameraViewAngle();
    result.fallback = logic->GetCameraFallback();
    result.localScale = logic->GetLocalScale() / scale;
  }
};

class VirtualDissectionModule : public QObject, public Module
{
  Q_OBJECT
  Q_PLUGIN_METADATA(IID TubularWorkbenchModule_iid)
  Q_INTERFACES(tubular::workbench::Module)

public:
  QString name() const override { return QStringLiteral("VirtualDissection"); }

  Description description() const override
  {
    using Kind = Setting::Kind;
    Description d;
    d.help =
        tr("<p>Unfolds a colon to a flat <b>dissection view</b>: the wall cut along a seam and "
           "laid out on the 2&pi; &times; <i>h</i> rectangle, shaded as seen from the "
           "centreline, so that the whole wall is seen at once.</p><p>A click in the flat view "
           "moves the 3D camera onto the centreline, looking at that spot, and marks it in both "
           "views; a click on the 3D surface marks it in the flat view. A model without "
           "cylindrical coordinates is parameterized first with the method below.</p>");
    d.acknowledgement = tr("Virtual dissection after the cylindrical parameterization of the colon "
                           "surface.");
    d.inputs = {{tr("Input model"), QStringLiteral("Model"), false}};
    d.outputs = {{tr("Flat model"), QStringLiteral("Model"), false},
                 {tr("Centreline"), QStringLiteral("Markups"), false}};
    d.settings = {
        {vtkVirtualDissectionLogic::MethodParameter,
         tr("Method"),
         Kind::Choice,
         {"stretch", "conformal", "haker", "none"},
         "stretch",
         0,
         0,
         0,
         tr("The parameterization of a model that has none yet (none: refuse such a model)")},
        {vtkVirtualDissectionLogic::MillimetresParameter,
         tr("Flat model in mm"),
         Kind::Boolean,
         {},
         "false",
         0,
         0,
         0,
         tr("Scale the flat rectangle to millimetres (mean radius)"),
         QString(),
         true},
        {vtkVirtualDissectionLogic::StripsParameter,
         tr("Strips"),
         Kind::Integer,
         {},
         "1",
         0,
         12,
         0,
         tr("Show the colon in this many strips of equal length side by side (0: as many as fill "
            "a landscape view best); a colon of several segments shows one strip per segment"),
         tr("Layout")},
        {vtkVirtualDissectionLogic::StripOverlapParameter,
         tr("Strip overlap (mm)"),
         Kind::Number,
         {},
         "15",
         0,
         1000,
         1,
         tr("How far neighbouring strips overlap, so that a lesion on a strip's end is seen whole "
            "on the next"),
         tr("Layout")},
        {vtkVirtualDissectionLogic::SegmentParameter,
         tr("Segment"),
         Kind::Integer,
         {},
         "0",
         0,
         1000000,
         0,
         tr("For a colon that collapsed in places (a surface of several segments): the one to "
            "unfold; 0 unfolds them all, each in its own strip in colon order"),
         tr("Layout")},
    };
    return d;
  }

  std::unique_ptr<Job> createJob(vtkTubularParameterNode* parameters,
                                 const std::vector<vtkTubularNode*>& inputs,
                                 const std::vector<vtkTubularNode*>& outputs,
                                 std::string& error) override
  {
    auto* input = firstInput<vtkTubularModelNode>(
        inputs, [](vtkTubularModelNode* n) { return n->GetPolyData() != nullptr; },
        "VirtualDissection: choose an input model that holds a surface", error);
    if (!input)
    {
      return nullptr;
    }
    auto job = std::make_unique<LogicJob<vtkVirtualDissectionLogic>>();
    vtkSmartPointer<vtkTubularModelNode> source = copyModel(input);
    vtkSmartPointer<vtkTubularParameterNode> settings = copyParameters(parameters);
    auto flat = vtkSmartPointer<vtkTubularModelNode>::New();
    auto centreline = vtkSmartPointer<vtkTubularMarkupsNode>::New();
    // Weak: the user may delete a chosen output node while the job runs.
    vtkWeakPointer<vtkTubularModelNode> flatTarget =
        vtkTubularModelNode::SafeDownCast(outputs.size() > 0 ? outputs[0] : nullptr);
    vtkWeakPointer<vtkTubularMarkupsNode> centrelineTarget =
        vtkTubularMarkupsNode::SafeDownCast(outputs.size() > 1 ? outputs[1] : nullptr);
    const std::string name = input->GetName();
    const std::string inputId = input->GetID();
    job->run = [source, settings, flat, centreline](vtkVirtualDissectionLogic* logic)
    { return logic->Unfold(source, settings, flat, centreline); };
    job->warningOf = [](vtkVirtualDissectionLogic* logic)
    {
      std::string warning =
          logic->GetRepaired() ? std::string("input ") + logic->GetRepairSummary() : std::string();
      if (*logic->GetDistortionWarning())
      {
        warning += (warning.empty() ? "" : "; ") + std::string(logic->GetDistortionWarning());
      }
      return warning;
    };
    job->finish = [=](vtkTubularScene* scene)
    {
      vtkTubularModelNode* f = commitModel(scene, flat, flatTarget, name + " flat");
      vtkTubularMarkupsNode* c =
          commitMarkups(scene, centreline, centrelineTarget, name + " centreline");
      referenceIfPresent(scene, f, "VirtualDissection.Surface", inputId);
      f->SetNodeReferenceID("VirtualDissection.Centreline", c->GetID());
      return std::vector<vtkTubularNode*>{f, c};
    };
    return job;
  }

  void afterRun(const std::vector<vtkTubularNode*>& outputs) override
  {
    if (outputs.size() >= 2)
    {
      show(vtkTubularModelNode::SafeDownCast(outputs[0]),
           vtkTubularMarkupsNode::SafeDownCast(outputs[1]));
    }
  }

  QWidget* createExtraPanel(QWidget* parent) override
  {
    auto* section = new CollapsibleSection(tr("Show a dissection"), false, parent);
    auto* form = new QFormLayout();
    flatSelector_ = new NodeSelector(QStringLiteral("Model"), false, false, section);
    centrelineSelector_ = new NodeSelector(QStringLiteral("Markups"), false, false, section);
    form->addRow(tr("Flat model:"), flatSelector_);
    form->addRow(tr("Centreline:"), centrelineSelector_);
    section->contentLayout()->addLayout(form);
    auto* button = new QPushButton(tr("Show in flat view"), section);
    button->setToolTip(tr("Link a flat model and its centreline (e.g. from a loaded scene) to the "
                          "views"));
    section->contentLayout()->addWidget(button);
    connect(button, &QPushButton::clicked, this,
            [this]
            {
              flatSelector_->setScene(context_->scene());
              centrelineSelector_->setScene(context_->scene());
              show(vtkTubularModelNode::SafeDownCast(flatSelector_->currentNode()),
                   vtkTubularMarkupsNode::SafeDownCast(centrelineSelector_->currentNode()));
            });
    flatSelector_->setScene(context_->scene());
    centrelineSelector_->setScene(context_->scene());
    return section;
  }

  void sceneLoaded() override
  {
    // A flat model that knows its centreline (as Unfold leaves them) is linked to the views at
    // once: a reopened dissection navigates without pressing "Show in flat view". The last one
    // made wins, as after a run.
    vtkTubularScene* scene = context_->scene();
    vtkTubularModelNode* flat = nullptr;
    vtkTubularMarkupsNode* centreline = nullptr;
    for (int i = 0; i < scene->GetNumberOfNodes(); ++i)
    {
      auto* model = vtkTubularModelNode::SafeDownCast(scene->GetNthNode(i));
      auto* line = model ? vtkTubularMarkupsNode::SafeDownCast(
                               model->GetNodeReference("VirtualDissection.Centreline"))
                         : nullptr;
      if (line && model->GetPolyData())
      {
        flat = model;
        centreline = line;
      }
    }
    if (flatSelector_ && centrelineSelector_)
    {
      flatSelector_->setScene(scene);
      centrelineSelector_->setScene(scene);
    }
    if (flat)
    {
      show(flat, centreline);
    }
  }

private:
  void show(vtkTubularModelNode* flat, vtkTubularMarkupsNode* centreline)
  {
    if (!flat || !centreline)
    {
      return;
    }
    navigator_ = std::make_unique<DissectionNavigator>();
    navigator_->flat = flat;
    navigator_->centreline = centreline;
    navigator_->scale = navigator_->logic->GetFlatScale(flat);
    if (navigator_->scale <= 0)
    {
      navigator_->scale = 1.0;
    }
    // Builds the navigation's search structures now rather than on the first click.
    const double centre[2] = {3.14159, 0.0};
    navigator_->logic->QueryParameter(flat, centreline, centre[0], centre[1]);
    auto* surface =
        vtkTubularModelNode::SafeDownCast(flat->GetNodeReference("VirtualDissection.Surface"));
    context_->showDissection(flat, surface, navigator_.get());
  }

  std::unique_ptr<DissectionNavigator> navigator_;
  NodeSelector* flatSelector_ = nullptr;
  NodeSelector* centrelineSelector_ = nullptr;
};

} // namespace tubular::workbench

#include "qTubularVirtualDissectionModule.moc"
