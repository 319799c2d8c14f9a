// TubularSSM's panel in the Workbench: builds a shape model from a folder of segmentations on
// a worker thread, and explores a model: the mean with sliders for its first modes (+-3 SD,
// that is +-3 sqrt(lambda)).

#include "LogicJob.h"
#include "Panels.h"
#include "Views.h"
#include "WorkbenchModule.h"

#include "Scene/ArrayNames.h"
#include "Scene/SceneStorage.h"
#include "Scene/vtkTubularShapeModelNode.h"
#include "vtkTubularSSMLogic.h"

#include <QDir>
#include <QFileDialog>
#include <QFormLayout>
#include <QLabel>
#include <QMessageBox>
#include <QObject>
#include <QPushButton>
#include <QSlider>
#include <QVBoxLayout>

#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkPointData.h>
#include <vtkPoints.h>

#include <cmath>

namespace tubular::workbench
{

namespace
{
constexpr int kSliders = 5;
constexpr const char* kInputFolder = "InputFolder";
constexpr const char* kSubjectTable = "SubjectTable";
constexpr const char* kOutputFolder = "OutputFolder";
} // namespace

class TubularSSMModule : public QObject, public Module
{
  Q_OBJECT
  Q_PLUGIN_METADATA(IID TubularWorkbenchModule_iid)
  Q_INTERFACES(tubular::workbench::Module)

public:
  QString name() const override { return QStringLiteral("TubularSSM"); }

  Description description() const override
  {
    using Kind = Setting::Kind;
    using L = vtkTubularSSMLogic;
    Description d;
    d.help = tr("<p>A statistical shape model of a population from a folder of segmentations "
                "(label maps, CT volumes, DICOM folders or surfaces), with a correspondence "
                "optimized by minimum description length. The output folder holds "
                "<tt>model.vtp</tt>, <tt>scores.csv</tt> and the corresponded subjects; the "
                "per-subject work is cached there.</p><p><b>Explore a model</b> shows the mean "
                "with sliders for the first modes, from -3 to +3 standard deviations.</p>");
    d.acknowledgement = tr("Correspondence by minimum description length on cylindrical "
                           "B-spline parameterizations.");
    d.outputs = {{tr("Shape model"), QStringLiteral("ShapeModel"), false}};
    d.settings = {
        {kInputFolder,
         tr("Subject folder"),
         Kind::Text,
         {},
         "",
         0,
         0,
         0,
         tr("One segmentation per subject; subjects.csv beside them when present")},
        {kSubjectTable,
         tr("Subject table"),
         Kind::Text,
         {},
         "",
         0,
         0,
         0,
         tr("id, side, group, pair, ... (empty: subjects.csv in the folder)")},
        {kOutputFolder,
         tr("Output folder"),
         Kind::Text,
         {},
         "",
         0,
         0,
         0,
         tr("New, empty, or written by TubularSSM before (its cache is reused)")},
        {L::LevelsParameter,
         tr("Levels"),
         Kind::Integer,
         {},
         "3",
         0,
         5,
         0,
         tr("Levels of the non-rigid correspondence (0: rigid only)")},
        {L::MethodParameter,
         tr("Parameterization"),
         Kind::Choice,
         {"stretch", "conformal"},
         "stretch",
         0,
         0,
         0,
         tr("The map of each subject onto the cylinder")},
        {L::ThreadsParameter, tr("Threads"), Kind::Integer, {}, "0", 0, 256, 0, tr("0: all cores")},
        {L::MaxIterationsParameter,
         tr("Iterations per stage"),
         Kind::Integer,
         {},
         "1000",
         1,
         1e6,
         0,
         tr("Limit of the optimizer per stage"),
         QString(),
         true},
        {L::InputKindParameter,
         tr("Input kind"),
         Kind::Choice,
         {"auto", "labelmap", "ct"},
         "auto",
         0,
         0,
         0,
         tr("How the files are read"),
         QString(),
         true},
    };
    return d;
  }

  std::unique_ptr<Job> createJob(vtkTubularParameterNode* parameters,
                                 const std::vector<vtkTubularNode*>&,
                                 const std::vector<vtkTubularNode*>& outputs,
                                 std::string& error) override
  {
    const auto value = [parameters](const char* name)
    {
      const char* v = parameters ? parameters->GetParameter(name) : nullptr;
      return std::string(v ? v : "");
    };
    const std::string input = value(kInputFolder), table = value(kSubjectTable),
                      output = value(kOutputFolder);
    if (input.empty() || output.empty())
    {
      error = "TubularSSM: set the subject folder and the output folder";
      return nullptr;
    }
    auto settings = vtkSmartPointer<vtkTubularParameterNode>::New();
    for (const std::string& key : parameters->GetParameterNames())
    {
      if (key != kInputFolder && key != kSubjectTable && key != kOutputFolder)
      {
        settings->SetParameter(key.c_str(), parameters->GetParameter(key.c_str()));
      }
    }
    auto job = std::make_unique<LogicJob<vtkTubularSSMLogic>>();
    auto model = vtkSmartPointer<vtkTubularShapeModelNode>::New();
    vtkWeakPointer<vtkTubularShapeModelNode> target =
        vtkTubularShapeModelNode::SafeDownCast(outputs.empty() ? nullptr : outputs[0]);
    job->run = [=](vtkTubularSSMLogic* logic)
    {
      return logic->BuildModel(input.c_str(), table.empty() ? nullptr : table.c_str(), settings,
                               output.c_str(), model);
    };
    job->finish = [=](vtkTubularScene* scene)
    {
      vtkTubularModelNode* node =
          commitModel(scene, model, target,
                      QDir(QString::fromStdString(output)).dirName().toStdString() + " model");
      node->SetAttribute("TubularSSM.OutputFolder", output.c_str());
      return std::vector<vtkTubularNode*>{node};
    };
    return job;
  }

  void afterRun(const std::vector<vtkTubularNode*>& outputs) override
  {
    if (!outputs.empty() && models_)
    {
      models_->setScene(context_->scene());
      models_->setCurrentNode(outputs[0]);
      showShape();
    }
  }

  QWidget* createExtraPanel(QWidget* parent) override
  {
    auto* section = new CollapsibleSection(tr("Explore a model"), false, parent);
    auto* form = new QFormLayout();
    models_ = new NodeSelector(QStringLiteral("ShapeModel"), false, false, section);
    models_->setObjectName("TubularSSM.ShapeModel");
    models_->setScene(context_->scene());
    form->addRow(tr("Shape model:"), models_);
    auto* load = new QPushButton(tr("Load model folder..."), section);
    form->addRow(QString(), load);
    for (int j = 0; j < kSliders; ++j)
    {
      auto* slider = new QSlider(Qt::Horizontal, section);
      slider->setObjectName(QStringLiteral("TubularSSM.Mode%1").arg(j + 1));
      slider->setRange(-300, 300);
      slider->setValue(0);
      slider->setTickPosition(QSlider::TicksBelow);
      slider->setTickInterval(100);
      labels_[j] = new QLabel(tr("Mode %1").arg(j + 1), section);
      form->addRow(labels_[j], slider);
      sliders_[j] = slider;
      connect(slider, &QSlider::valueChanged, this, [this] { showShape(); });
    }
    auto* reset = new QPushButton(tr("Mean shape"), section);
    form->addRow(QString(), reset);
    section->contentLayout()->addLayout(form);
    connect(reset, &QPushButton::clicked, this,
            [this]
            {
              for (QSlider* s : sliders_)
              {
                s->blockSignals(true);
                s->setValue(0);
                s->blockSignals(false);
              }
              showShape();
            });
    connect(models_, QOverload<int>::of(&QComboBox::activated), this, [this] { showShape(); });
    connect(load, &QPushButton::clicked, this,
            [this, parent]
            {
              const QString folder =
                  QFileDialog::getExistingDirectory(parent, tr("A TubularSSM output folder"));
              std::string error;
              if (!folder.isEmpty() && !loadFolder(folder.toStdString(), error))
              {
                QMessageBox::critical(parent, tr("TubularSSM"), QString::fromStdString(error));
              }
            });
    return section;
  }

  bool setExtraParameter(const QString& name, const QString& value) override
  {
    if (name.startsWith("Mode") && name.mid(4).toInt() >= 1 && name.mid(4).toInt() <= kSliders &&
        sliders_[0])
    {
      sliders_[name.mid(4).toInt() - 1]->setValue(
          static_cast<int>(std::lround(100.0 * value.toDouble())));
      showShape();
      return true;
    }
    if (name == "ModelFolder")
    {
      std::string error;
      return loadFolder(value.toStdString(), error);
    }
    if (name == "ShapeModel" && models_)
    {
      models_->setScene(context_->scene());
      vtkTubularNode* node = context_->scene()->GetNodeByID(value.toUtf8().constData());
      if (!node)
      {
        node = context_->scene()->GetFirstNodeByName(value.toUtf8().constData());
      }
      if (!models_->setCurrentNode(node))
      {
        return false;
      }
      showShape();
      return true;
    }
    return false;
  }

private:
  bool loadFolder(const std::string& folder, std::string& error)
  {
    auto node = vtkSmartPointer<vtkTubularShapeModelNode>::New();
    try
    {
      tubular::readNodeData(node, folder + "/model.vtp");
    }
    catch (const std::exception& e)
    {
      error = "TubularSSM: '" + folder + "' is not a model folder: " + e.what();
      return false;
    }
    node->SetName(
        (QDir(QString::fromStdString(folder)).dirName().toStdString() + " model").c_str());
    node->SetAttribute("TubularSSM.OutputFolder", folder.c_str());
    context_->scene()->AddNode(node);
    models_->setScene(context_->scene());
    models_->setCurrentNode(node);
    showShape();
    return true;
  }

  /// The mean plus the chosen multiples of each mode (mm at one SD) as the model "<name> shape".
  void showShape()
  {
    auto* model =
        vtkTubularShapeModelNode::SafeDownCast(models_ ? models_->currentNode() : nullptr);
    if (!model || !model->GetPolyData())
    {
      return;
    }
    vtkPolyData* mean = model->GetPolyData();
    vtkDataArray* variances = mean->GetFieldData()->GetArray(arrays::Variances);
    double total = 0.0;
    for (vtkIdType j = 0; variances && j < variances->GetNumberOfTuples(); ++j)
    {
      total += variances->GetTuple1(j);
    }
    vtkNew<vtkPoints> points;
    points->DeepCopy(mean->GetPoints());
    for (int j = 0; j < kSliders; ++j)
    {
      const std::string name = std::string(arrays::ModePrefix) + std::to_string(j + 1);
      vtkDataArray* mode = mean->GetPointData()->GetArray(name.c_str());
      if (mode && (mode->GetNumberOfComponents() != 3 ||
                   mode->GetNumberOfTuples() < points->GetNumberOfPoints()))
      {
        mode = nullptr; // not a displacement per landmark: not a mode of this model
      }
      sliders_[j]->setEnabled(mode != nullptr);
      const double b = sliders_[j]->value() / 100.0;
      if (!mode)
      {
        labels_[j]->setText(tr("Mode %1 (none)").arg(j + 1));
        continue;
      }
      const double lambda =
          variances && j < variances->GetNumberOfTuples() ? variances->GetTuple1(j) : 0.0;
      // lambda is the variance of the whole 3 n_p-vector: one SD moves the landmarks by
      // sqrt(lambda / n_p) mm in the root mean square, and the mode array says how far at most.
      double largest = 0.0;
      for (vtkIdType i = 0; i < points->GetNumberOfPoints(); ++i)
      {
        double d[3];
        mode->GetTuple(i, d);
        largest = std::max(largest, std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]));
      }
      const double perLandmark =
          std::sqrt(std::max(0.0, lambda) / std::max<vtkIdType>(1, points->GetNumberOfPoints()));
      labels_[j]->setText(tr("Mode %1 (%2 %; 1 SD moves the landmarks %3 mm RMS, %4 mm at "
                             "most): %5 SD")
                              .arg(j + 1)
                              .arg(total > 0 ? 100.0 * lambda / total : 0.0, 0, 'f', 1)
                              .arg(perLandmark, 0, 'f', 2)
                              .arg(largest, 0, 'f', 2)
                              .arg(b, 0, 'f', 2));
      if (b == 0.0)
      {
        continue;
      }
      for (vtkIdType i = 0; i < points->GetNumberOfPoints(); ++i)
      {
        double p[3], d[3];
        points->GetPoint(i, p);
        mode->GetTuple(i, d);
        points->SetPoint(i, p[0] + b * d[0], p[1] + b * d[1], p[2] + b * d[2]);
      }
    }
    const std::string shapeName = std::string(model->GetName()) + " shape";
    vtkTubularModelNode* shape = nullptr;
    vtkTubularScene* scene = context_->scene();
    for (int i = 0; i < scene->GetNumberOfNodes(); ++i)
    {
      auto* candidate = vtkTubularModelNode::SafeDownCast(scene->GetNthNode(i));
      if (candidate && candidate->GetAttribute("TubularSSM.ShapeOf") &&
          std::string(candidate->GetAttribute("TubularSSM.ShapeOf")) == model->GetID())
      {
        shape = candidate;
      }
    }
    vtkNew<vtkPolyData> surface;
    surface->SetPoints(points);
    surface->SetPolys(mean->GetPolys());
    if (!shape)
    {
      vtkNew<vtkTubularModelNode> made;
      made->SetName(shapeName.c_str());
      made->SetAttribute("TubularSSM.ShapeOf", model->GetID());
      made->SetAttribute(display::Color, "0.85,0.80,0.65");
      made->SetAndObservePolyData(surface);
      scene->AddNode(made);
      model->SetAttribute(display::Visible, "0");
      context_->frameModel(made);
    }
    else
    {
      shape->SetAndObservePolyData(surface);
    }
    context_->requestRender();
  }

  NodeSelector* models_ = nullptr;
  std::array<QSlider*, kSliders> sliders_{};
  std::array<QLabel*, kSliders> labels_{};
};

} // namespace tubular::workbench

#include "qTubularSSMModule.moc"
