// CylParam's panel in the Workbench: the settings of its parameter node, the run on a worker
// thread, the parameterized model (and optionally its textured display copy) into the scene.

#include "LogicJob.h"
#include "WorkbenchModule.h"

#include "vtkCylParamLogic.h"

#include <QObject>

namespace tubular::workbench
{

class CylParamModule : public QObject, public Module
{
  Q_OBJECT
  Q_PLUGIN_METADATA(IID TubularWorkbenchModule_iid)
  Q_INTERFACES(tubular::workbench::Module)

public:
  QString name() const override { return QStringLiteral("CylParam"); }

  Description description() const override
  {
    using Kind = Setting::Kind;
    Description d;
    d.help =
        tr("<p>Maps a tube-shaped surface onto a cylinder of optimal length <i>h</i>: the "
           "stretch-minimizing map (default) balances angle and area distortion; the conformal "
           "map preserves angles and takes one linear solve; Haker's method is the reference "
           "conformal method.</p><p>The output carries the point array "
           "<tt>CylindricalCoordinates</tt> (angle, axial), the distortions as cell arrays and "
           "<i>h</i> in its field data. A closed surface (a bone) needs <b>Open ends</b>.</p>");
    d.acknowledgement = tr("Methods after the cylindrical parameterization of tubular surfaces by "
                           "conformal and stretch-minimizing maps.");
    d.inputs = {{tr("Input model"), QStringLiteral("Model"), false}};
    d.outputs = {{tr("Parameterized model"), QStringLiteral("Model"), false},
                 {tr("Display model"), QStringLiteral("Model"), true}};
    d.settings = {
        {vtkCylParamLogic::MethodParameter,
         tr("Method"),
         Kind::Choice,
         {"stretch", "conformal", "haker"},
         "stretch",
         0,
         0,
         0,
         tr("stretch: balances angle and area distortion; conformal: angle-preserving, one linear "
            "solve; haker: the reference conformal method")},
        {vtkCylParamLogic::OpenEndsParameter,
         tr("Open ends"),
         Kind::Boolean,
         {},
         "false",
         0,
         0,
         0,
         tr("Punch a hole at each end of a closed surface (along its longest axis)")},
        {vtkCylParamLogic::OpeningRadiusParameter,
         tr("Opening radius (mm)"),
         Kind::Number,
         {},
         "0",
         0,
         1e4,
         2,
         tr("Radius of the holes; 0 chooses it from the surface")},
        {vtkCylParamLogic::AllowFlippedTrianglesParameter,
         tr("Allow flipped triangles"),
         Kind::Boolean,
         {},
         "false",
         0,
         0,
         0,
         tr("Keep a map that reverses triangles instead of failing"),
         QString(),
         true},
        {vtkCylParamLogic::OpeningPointsParameter,
         tr("Opening points"),
         Kind::Text,
         {},
         "",
         0,
         0,
         0,
         tr("Six numbers (RAS mm): the centres of the two holes"),
         QString(),
         true},
        {vtkCylParamLogic::FirstEndPointParameter,
         tr("First end point"),
         Kind::Point,
         {},
         "",
         0,
         0,
         0,
         tr("The end that gets axial coordinate 0 (RAS mm)"),
         QString(),
         true},
        {vtkCylParamLogic::PinsParameter,
         tr("Pins"),
         Kind::Text,
         {},
         "",
         0,
         0,
         0,
         tr("vertex,angle,axial;... landmarks held at given coordinates"),
         QString(),
         true},
        {vtkCylParamLogic::SeamStartVertexParameter,
         tr("Seam start vertex"),
         Kind::Integer,
         {},
         "-1",
         -1,
         2e9,
         0,
         tr("The vertex on the first boundary where the seam starts; -1: automatic"),
         QString(),
         true},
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
        "CylParam: choose an input model that holds a surface", error);
    if (!input)
    {
      return nullptr;
    }
    auto job = std::make_unique<LogicJob<vtkCylParamLogic>>();
    vtkSmartPointer<vtkTubularModelNode> source = copyModel(input);
    vtkSmartPointer<vtkTubularParameterNode> settings = copyParameters(parameters);
    auto result = vtkSmartPointer<vtkTubularModelNode>::New();
    vtkSmartPointer<vtkTubularModelNode> display;
    // Weak: the user may delete a chosen output node while the job runs.
    vtkWeakPointer<vtkTubularModelNode> target =
        vtkTubularModelNode::SafeDownCast(outputs.size() > 0 ? outputs[0] : nullptr);
    vtkWeakPointer<vtkTubularModelNode> displayTarget =
        vtkTubularModelNode::SafeDownCast(outputs.size() > 1 ? outputs[1] : nullptr);
    if (displayTarget)
    {
      display = vtkSmartPointer<vtkTubularModelNode>::New();
    }
    const std::string inputId = input->GetID();
    const std::string name = std::string(input->GetName()) + " parameterized";
    job->run = [source, settings, result, display](vtkCylParamLogic* logic)
    { return logic->Parameterize(source, settings, result, display); };
    job->finish = [result, display, target, displayTarget, inputId, name](vtkTubularScene* scene)
    {
      std::vector<vtkTubularNode*> nodes;
      vtkTubularModelNode* out = commitModel(scene, result, target, name);
      referenceIfPresent(scene, out, "CylParam.Input", inputId);
      nodes.push_back(out);
      if (display)
      {
        vtkTubularModelNode* shown = commitModel(scene, display, displayTarget, name + " display");
        shown->SetNodeReferenceID("CylParam.Parameterized", out->GetID());
        nodes.push_back(shown);
      }
      return nodes;
    };
    return job;
  }
};

} // namespace tubular::workbench

#include "qTubularCylParamModule.moc"
