// ColonRegistration's panel in the Workbench: registers two scans of one colon (supine and prone)
// in the background, with progress and Cancel, and finds the source points (findings, polyp
// candidates) again on the target. The list gives each point on the target, uncertain ones
// said; choosing one brings the views to it on the target scan; "Add as findings" proposes them
// as findings of the target scan.

#include "LogicJob.h"
#include "Panels.h"
#include "Scene/vtkTubularScene.h"
#include "WorkbenchModule.h"

#include "vtkColonRegistrationLogic.h"

#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QObject>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>
#include <QWidget>

#include <vtkWeakPointer.h>

namespace tubular::workbench
{

class ColonRegistrationModule : public QObject, public Module
{
  Q_OBJECT
  Q_PLUGIN_METADATA(IID TubularWorkbenchModule_iid)
  Q_INTERFACES(tubular::workbench::Module)

public:
  QString name() const override { return QStringLiteral("ColonRegistration"); }

  Description description() const override
  {
    using Kind = Setting::Kind;
    Description d;
    d.help = tr("<p><b>Prone-supine registration</b>: maps the wall of one scan of a colon onto "
                "the other's through their cylindrical maps (haustral folds, teniae and polyps "
                "aligned along and around the colon, then a smooth one-to-one refinement), and "
                "finds the source points (findings, polyp candidates) again on the target.</p>"
                "<p>The list gives each point on the target; <i>uncertain</i> ones lie where the "
                "map cannot know (beyond an end of either scan). Choosing one brings the views "
                "to it; <i>Add as findings</i> proposes them as findings on the target. A pair "
                "that shares no structure is reported as a poor match.</p>");
    d.acknowledgement = tr("Haustral folds as a barcode matched by dynamic time warping.");
    d.inputs = {{tr("Source colon"), QStringLiteral("Model"), false},
                {tr("Target colon"), QStringLiteral("Model"), false},
                {tr("Source points"), QStringLiteral("Markups"), true}};
    d.outputs = {{tr("Target points"), QStringLiteral("Markups"), true},
                 {tr("Source flat model"), QStringLiteral("Model"), true},
                 {tr("Target flat model"), QStringLiteral("Model"), true}};
    d.settings = {
        {vtkColonRegistrationLogic::MethodParameter,
         tr("Parameterization"),
         Kind::Choice,
         {"stretch", "conformal"},
         "stretch",
         0,
         0,
         0,
         tr("For a plain surface: how it is mapped onto a cylinder first (a model made by "
            "CylParam keeps its map)")},
        {vtkColonRegistrationLogic::LevelsParameter,
         tr("Refinement levels"),
         Kind::Integer,
         {},
         "3",
         0,
         5,
         0,
         tr("Levels of the B-spline refinement (0: the coarse alignment alone)")},
        {vtkColonRegistrationLogic::SourceSegmentParameter,
         tr("Source segment"),
         Kind::Integer,
         {},
         "0",
         0,
         1000000,
         0,
         tr("For a colon of several segments: the one to register (0: a colon of one)"),
         QString(),
         true},
        {vtkColonRegistrationLogic::TargetSegmentParameter,
         tr("Target segment"),
         Kind::Integer,
         {},
         "0",
         0,
         1000000,
         0,
         tr("The same for the target"),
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
    auto* source = vtkTubularModelNode::SafeDownCast(inputs.size() > 0 ? inputs[0] : nullptr);
    auto* target = vtkTubularModelNode::SafeDownCast(inputs.size() > 1 ? inputs[1] : nullptr);
    if (!source || !source->GetPolyData() || !target || !target->GetPolyData())
    {
      error = "ColonRegistration: choose a source and a target model that hold colon surfaces";
      return nullptr;
    }
    if (source == target)
    {
      error = "ColonRegistration: the source and the target are the same model; choose the "
              "other scan as the target";
      return nullptr;
    }
    auto* points = vtkTubularMarkupsNode::SafeDownCast(inputs.size() > 2 ? inputs[2] : nullptr);
    auto job = std::make_unique<LogicJob<vtkColonRegistrationLogic>>();
    vtkSmartPointer<vtkTubularModelNode> a = copyModel(source), b = copyModel(target);
    vtkSmartPointer<vtkTubularParameterNode> settings = copyParameters(parameters);
    vtkSmartPointer<vtkTubularMarkupsNode> pointsCopy;
    if (points)
    {
      pointsCopy = vtkSmartPointer<vtkTubularMarkupsNode>::New();
      pointsCopy->SetName(points->GetName());
      for (int i = 0; i < points->GetNumberOfControlPoints(); ++i)
      {
        double p[3];
        points->GetNthControlPointPosition(i, p);
        const int k =
            pointsCopy->AddControlPoint(p[0], p[1], p[2], points->GetNthControlPointLabel(i));
        pointsCopy->SetNthControlPointDescription(k, points->GetNthControlPointDescription(i));
      }
    }
    auto found = vtkSmartPointer<vtkTubularMarkupsNode>::New();
    auto sourceFlat = vtkSmartPointer<vtkTubularModelNode>::New();
    auto targetFlat = vtkSmartPointer<vtkTubularModelNode>::New();
    vtkWeakPointer<vtkTubularMarkupsNode> foundTarget =
        vtkTubularMarkupsNode::SafeDownCast(outputs.size() > 0 ? outputs[0] : nullptr);
    vtkWeakPointer<vtkTubularModelNode> sourceFlatTarget =
        vtkTubularModelNode::SafeDownCast(outputs.size() > 1 ? outputs[1] : nullptr);
    vtkWeakPointer<vtkTubularModelNode> targetFlatTarget =
        vtkTubularModelNode::SafeDownCast(outputs.size() > 2 ? outputs[2] : nullptr);
    const bool flats = sourceFlatTarget || targetFlatTarget;
    const std::string sourceName = source->GetName(), targetName = target->GetName();
    const std::string pointsName = points ? points->GetName() : "";
    job->run = [=](vtkColonRegistrationLogic* logic)
    {
      return logic->RegisterColons(a, b, settings, pointsCopy, pointsCopy ? found.Get() : nullptr,
                                   flats ? sourceFlat.Get() : nullptr,
                                   flats ? targetFlat.Get() : nullptr);
    };
    job->warningOf = [](vtkColonRegistrationLogic* logic)
    {
      std::string warning;
      if (logic->GetPoorMatch())
      {
        warning = "a poor match: the two walls share too little structure, do not trust the "
                  "mapped points";
      }
      if (logic->GetNumberOfUncertainPoints() > 0)
      {
        warning += std::string(warning.empty() ? "" : "; ") +
                   std::to_string(logic->GetNumberOfUncertainPoints()) +
                   " point(s) uncertain (beyond an end of a scan)";
      }
      return warning;
    };
    auto* self = this;
    auto* logic = job->logic.Get();
    job->finish = [=](vtkTubularScene* scene)
    {
      self->report_ = QString::fromStdString(logic->GetReport());
      std::vector<vtkTubularNode*> made;
      if (pointsCopy)
      {
        found->SetAttribute("Display.Color", "0.2,0.8,1");
        made.push_back(commitMarkups(scene, found, foundTarget, pointsName + " on " + targetName));
      }
      if (flats)
      {
        made.push_back(commitModel(scene, sourceFlat, sourceFlatTarget, sourceName + " flat"));
        made.push_back(commitModel(scene, targetFlat, targetFlatTarget, targetName + " flat"));
      }
      return made;
    };
    return job;
  }

  void afterRun(const std::vector<vtkTubularNode*>& outputs) override
  {
    shown_ = outputs.empty() ? nullptr : vtkTubularMarkupsNode::SafeDownCast(outputs[0]);
    refreshList();
  }

  QWidget* createExtraPanel(QWidget* parent) override
  {
    auto* section = new CollapsibleSection(tr("Points on the target"), false, parent);
    table_ =
        makeResultList("RegisteredPointsList", {tr("Point"), tr("On the target")}, 120, section);
    section->contentLayout()->addWidget(table_);
    auto* add = new QPushButton(tr("Add as findings"), section);
    add->setObjectName("AddRegisteredFindings");
    add->setToolTip(tr("Proposes every point found on the target as a finding there"));
    addButton_ = add;
    section->contentLayout()->addWidget(add);
    status_ = new QLabel(section);
    status_->setWordWrap(true);
    status_->setObjectName("RegistrationSummary");
    section->contentLayout()->addWidget(status_);
    connect(table_, &QTableWidget::itemSelectionChanged, this, [this] { goToChosen(); });
    connect(add, &QPushButton::clicked, this, [this] { addFindings(); });
    refreshList();
    return section;
  }

  /// For scripts: "ChoosePoint" = a point's label (its row is selected), "AddFindings" = any
  /// value (the button is clicked).
  bool setExtraParameter(const QString& name, const QString& value) override
  {
    if (!table_)
    {
      return false;
    }
    if (name == QLatin1String("ChoosePoint"))
    {
      for (int row = 0; row < table_->rowCount(); ++row)
      {
        if (table_->item(row, 0)->text() == value)
        {
          table_->selectRow(row);
          return true;
        }
      }
      return false;
    }
    if (name == QLatin1String("AddFindings"))
    {
      addButton_->click();
      return true;
    }
    return false;
  }

private:
  void refreshList()
  {
    if (!table_)
    {
      return;
    }
    table_->setRowCount(0);
    const int n = shown_ ? shown_->GetNumberOfControlPoints() : 0;
    for (int i = 0; i < n; ++i)
    {
      const int row = table_->rowCount();
      table_->insertRow(row);
      const char* label = shown_->GetNthControlPointLabel(i);
      const QString description = QString::fromUtf8(shown_->GetNthControlPointDescription(i));
      auto* item = new QTableWidgetItem(QString::fromUtf8(label ? label : ""));
      item->setData(Qt::UserRole, i);
      table_->setItem(row, 0, item);
      double p[3];
      shown_->GetNthControlPointPosition(i, p);
      const bool uncertain = description.contains(QLatin1String("uncertain"));
      auto* where = new QTableWidgetItem(QStringLiteral("%1, %2, %3 (LPS)%4")
                                             .arg(-p[0], 0, 'f', 1)
                                             .arg(-p[1], 0, 'f', 1)
                                             .arg(p[2], 0, 'f', 1)
                                             .arg(uncertain ? tr(" - uncertain") : QString()));
      where->setToolTip(description);
      table_->setItem(row, 1, where);
    }
    addButton_->setEnabled(n > 0);
    status_->setText(report_.trimmed());
  }

  void goToChosen()
  {
    const auto rows = table_->selectionModel()->selectedRows();
    if (!shown_ || rows.isEmpty() || !context_)
    {
      return;
    }
    const int i = table_->item(rows.front().row(), 0)->data(Qt::UserRole).toInt();
    double p[3];
    shown_->GetNthControlPointPosition(i, p);
    context_->goToSurfacePoint(
        p, tr("%1 on the target").arg(QString::fromUtf8(shown_->GetNthControlPointLabel(i))));
  }

  void addFindings()
  {
    if (!shown_ || !context_)
    {
      return;
    }
    for (int i = 0; i < shown_->GetNumberOfControlPoints(); ++i)
    {
      double p[3];
      shown_->GetNthControlPointPosition(i, p);
      context_->addFindingAt(p, shown_->GetNthControlPointLabel(i),
                             std::string("from the other scan; ") +
                                 shown_->GetNthControlPointDescription(i));
    }
  }

  vtkWeakPointer<vtkTubularMarkupsNode> shown_;
  QTableWidget* table_ = nullptr;
  QPushButton* addButton_ = nullptr;
  QLabel* status_ = nullptr;
  QString report_;
};

} // namespace tubular::workbench

#include "qTubularColonRegistrationModule.moc"
