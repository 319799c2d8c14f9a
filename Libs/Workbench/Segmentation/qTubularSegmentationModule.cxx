// Segmentation's panel in the Workbench: a CT volume or label map to a clean surface (the colon
// lumen, a bone, labels), with the seed point taken from a click in a slice view.

#include "LogicJob.h"
#include "WorkbenchModule.h"

#include "Scene/vtkTubularVolumeNode.h"
#include "vtkTubularSegmentationLogic.h"

#include <QObject>

#include <vtkImageData.h>
#include <vtkMatrix4x4.h>

namespace tubular::workbench
{

class SegmentationModule : public QObject, public Module
{
  Q_OBJECT
  Q_PLUGIN_METADATA(IID TubularWorkbenchModule_iid)
  Q_INTERFACES(tubular::workbench::Module)

public:
  QString name() const override { return QStringLiteral("Segmentation"); }

  Description description() const override
  {
    using Kind = Setting::Kind;
    using L = vtkTubularSegmentationLogic;
    const QString preset = tr("empty: the preset's value");
    Description d;
    d.help =
        tr("<p>Turns a CT volume or a label map into a clean surface ready for CylParam.</p>"
           "<ul><li><b>colon</b>: the air-filled lumen of a CT colonography (&le; -800 HU), "
           "the largest air component inside the body or the one at the seed point, opened at "
           "its two ends;</li><li><b>bone</b>: an elongated bone (&ge; 700 HU), closed gaps, "
           "opened at its long axis' ends;</li><li><b>labels</b>: the voxels of given labels, "
           "closed.</li></ul><p>Settings left empty take the preset's value. <b>Pick</b> takes "
           "the seed from a click in a slice view.</p>");
    d.acknowledgement = tr("Segmentation with ITK and VTK's flying edges.");
    d.inputs = {{tr("Input volume"), QStringLiteral("Volume|LabelMap"), false}};
    d.outputs = {{tr("Surface"), QStringLiteral("Model"), false}};
    d.settings = {
        {L::PresetParameter,
         tr("Preset"),
         Kind::Choice,
         {"colon", "bone", "labels"},
         "colon",
         0,
         0,
         0,
         tr("What to segment")},
        {L::ComponentParameter,
         tr("Component"),
         Kind::Choice,
         {"", "largest", "inside", "seed", "all"},
         "",
         0,
         0,
         0,
         tr("Which connected part to keep; ") + preset},
        {L::SeedPointParameter,
         tr("Seed point"),
         Kind::Point,
         {},
         "",
         0,
         0,
         0,
         tr("A point inside the part to keep (RAS mm), with Component = seed")},
        {L::LowerThresholdParameter, tr("Lower threshold"), Kind::Text, {}, "", 0, 0, 0, preset},
        {L::UpperThresholdParameter, tr("Upper threshold"), Kind::Text, {}, "", 0, 0, 0, preset},
        {L::LabelsParameter,
         tr("Labels"),
         Kind::Text,
         {},
         "",
         0,
         0,
         0,
         tr("Label values, e.g. 20,21 (labels preset)")},
        {L::TargetTrianglesParameter,
         tr("Target triangles"),
         Kind::Text,
         {},
         "",
         0,
         0,
         0,
         tr("Decimate to about this many triangles (0: keep all); ") + preset},
        {L::OpeningParameter,
         tr("Opening"),
         Kind::Choice,
         {"", "none", "ends", "axis", "points"},
         "",
         0,
         0,
         0,
         tr("How the ends are opened; ") + preset,
         QString(),
         true},
        {L::SmoothingParameter,
         tr("Smoothing"),
         Kind::Text,
         {},
         "",
         0,
         0,
         0,
         tr("0 to 1; ") + preset,
         QString(),
         true},
        {L::ClosingIterationsParameter,
         tr("Closing iterations"),
         Kind::Text,
         {},
         "",
         0,
         0,
         0,
         preset,
         QString(),
         true},
        {L::MinimumComponentSizeParameter,
         tr("Minimum component size"),
         Kind::Text,
         {},
         "",
         0,
         0,
         0,
         tr("voxels; ") + preset,
         QString(),
         true},
        {L::FillCavitiesParameter,
         tr("Fill cavities"),
         Kind::Choice,
         {"", "true", "false"},
         "",
         0,
         0,
         0,
         preset,
         QString(),
         true},
        {L::ClipBoxParameter,
         tr("Clip box"),
         Kind::Text,
         {},
         "",
         0,
         0,
         0,
         tr("Six numbers (RAS mm): R-min, R-max, A-min, A-max, S-min, S-max"),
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
    auto* input = firstInput<vtkTubularVolumeNode>(
        inputs, [](vtkTubularVolumeNode* n) { return n->GetImageData() != nullptr; },
        "Segmentation: choose an input volume that holds an image", error);
    if (!input)
    {
      return nullptr;
    }
    // A copy for the worker thread: the slice views keep drawing the original.
    vtkSmartPointer<vtkTubularVolumeNode> source;
    source.TakeReference(vtkTubularVolumeNode::SafeDownCast(input->NewInstance()));
    source->SetName(input->GetName());
    vtkNew<vtkImageData> image;
    image->DeepCopy(input->GetImageData());
    source->SetAndObserveImageData(image);
    vtkNew<vtkMatrix4x4> matrix;
    input->GetIJKToRASMatrix(matrix);
    source->SetIJKToRASMatrix(matrix);
    // Settings left empty take the preset's values.
    vtkSmartPointer<vtkTubularParameterNode> settings =
        vtkSmartPointer<vtkTubularParameterNode>::New();
    for (const std::string& key :
         parameters ? parameters->GetParameterNames() : std::vector<std::string>())
    {
      const char* value = parameters->GetParameter(key.c_str());
      if (value && *value)
      {
        settings->SetParameter(key.c_str(), value);
      }
    }
    auto job = std::make_unique<LogicJob<vtkTubularSegmentationLogic>>();
    auto result = vtkSmartPointer<vtkTubularModelNode>::New();
    vtkWeakPointer<vtkTubularModelNode> target =
        vtkTubularModelNode::SafeDownCast(outputs.empty() ? nullptr : outputs[0]);
    const std::string name = std::string(input->GetName()) + " surface";
    job->run = [source, settings, result](vtkTubularSegmentationLogic* logic)
    { return logic->Segment(source, settings, result); };
    job->finish = [result, target, name](vtkTubularScene* scene)
    { return std::vector<vtkTubularNode*>{commitModel(scene, result, target, name)}; };
    return job;
  }

  void afterRun(const std::vector<vtkTubularNode*>& outputs) override
  {
    if (!outputs.empty())
    {
      context_->frameModel(vtkTubularModelNode::SafeDownCast(outputs[0]));
    }
  }
};

} // namespace tubular::workbench

#include "qTubularSegmentationModule.moc"
