// PolypCandidates' panel in the Workbench: finds polyp candidates on a colon surface and lists
// them in rank order; choosing one brings the views to it (the flat view's marker, the 3D camera
// through the linked dissection, the slices), Accept makes it a finding, Reject hides it. The
// candidates show as rings in the flat view.

#include "LogicJob.h"
#include "Panels.h"
#include "Scene/vtkTubularScene.h"
#include "WorkbenchModule.h"

#include "vtkPolypCandidatesLogic.h"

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

class PolypCandidatesModule : public QObject, public Module
{
  Q_OBJECT
  Q_PLUGIN_METADATA(IID TubularWorkbenchModule_iid)
  Q_INTERFACES(tubular::workbench::Module)

public:
  /// Control point descriptions start with this once reviewed (the point stays in the file).
  static constexpr const char* kRejected = "rejected: ";
  static constexpr const char* kAccepted = "accepted: ";

  QString name() const override { return QStringLiteral("PolypCandidates"); }

  Description description() const override
  {
    using Kind = Setting::Kind;
    Description d;
    d.help = tr("<p>Marks <b>polyp candidates</b> on a colon surface for a second look: cap-like "
                "regions of the wall at the scale of polyps, measured against the wall around "
                "them; haustral folds, teniae, flat bumps and the openings are dropped.</p><p>The "
                "list gives them in rank order with their size (the diameter at the base), "
                "height and score. Choosing one brings the flat, 3D and slice views to it; "
                "<i>Accept</i> makes it a finding, <i>Reject</i> hides it. In the flat view the "
                "candidates show as rings.</p>");
    d.acknowledgement = tr("Shape index and curvedness of the colon wall as polyp features.");
    d.inputs = {{tr("Colon model"), QStringLiteral("Model"), false}};
    d.outputs = {{tr("Candidates"), QStringLiteral("Markups"), false},
                 {tr("Model with features"), QStringLiteral("Model"), true}};
    d.settings = {
        {vtkPolypCandidatesLogic::MinimumSizeParameter,
         tr("Minimum size (mm)"),
         Kind::Number,
         {},
         "6",
         0,
         100,
         1,
         tr("Candidates whose base is smaller are dropped (6 mm: the size from which polyps are "
            "reported)")},
        {vtkPolypCandidatesLogic::SensitivityParameter,
         tr("Sensitivity"),
         Kind::Choice,
         {"low", "medium", "high"},
         "medium",
         0,
         0,
         0,
         tr("low: fewer false candidates; high: more polyps found, more false candidates")},
        {vtkPolypCandidatesLogic::SegmentParameter,
         tr("Segment"),
         Kind::Integer,
         {},
         "0",
         0,
         1000000,
         0,
         tr("For a colon of several segments: the one to search (0: all)"),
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
        "PolypCandidates: choose an input model that holds a colon surface", error);
    if (!input)
    {
      return nullptr;
    }
    auto job = std::make_unique<LogicJob<vtkPolypCandidatesLogic>>();
    vtkSmartPointer<vtkTubularModelNode> source = copyModel(input);
    vtkSmartPointer<vtkTubularParameterNode> settings = copyParameters(parameters);
    auto candidates = vtkSmartPointer<vtkTubularMarkupsNode>::New();
    vtkWeakPointer<vtkTubularMarkupsNode> candidatesTarget =
        vtkTubularMarkupsNode::SafeDownCast(outputs.size() > 0 ? outputs[0] : nullptr);
    vtkWeakPointer<vtkTubularModelNode> featuresTarget =
        vtkTubularModelNode::SafeDownCast(outputs.size() > 1 ? outputs[1] : nullptr);
    const bool features = featuresTarget != nullptr;
    auto model = vtkSmartPointer<vtkTubularModelNode>::New();
    const std::string name = input->GetName();
    job->run = [source, settings, candidates, model, features](vtkPolypCandidatesLogic* logic)
    { return logic->Detect(source, settings, candidates, features ? model.Get() : nullptr); };
    job->finish = [=](vtkTubularScene* scene)
    {
      // Rings in the flat view, a colour of their own.
      candidates->SetAttribute("Display.Glyph", "ring");
      candidates->SetAttribute("Display.Color", "1,0.85,0.1");
      vtkTubularMarkupsNode* c =
          commitMarkups(scene, candidates, candidatesTarget, name + " polyp candidates");
      std::vector<vtkTubularNode*> made{c};
      if (features)
      {
        made.push_back(commitModel(scene, model, featuresTarget, name + " features"));
      }
      return made;
    };
    return job;
  }

  void afterRun(const std::vector<vtkTubularNode*>& outputs) override
  {
    shown_ = outputs.empty() ? nullptr : vtkTubularMarkupsNode::SafeDownCast(outputs[0]);
    refreshList();
    if (table_ && table_->rowCount() > 0)
    {
      table_->selectRow(0);
    }
  }

  QWidget* createExtraPanel(QWidget* parent) override
  {
    auto* section = new CollapsibleSection(tr("Candidates"), false, parent);
    table_ =
        makeResultList("PolypCandidatesList",
                       {tr("#"), tr("Size (mm)"), tr("Height (mm)"), tr("Score")}, 160, section);
    section->contentLayout()->addWidget(table_);
    auto* buttons = new QHBoxLayout();
    auto* accept = new QPushButton(tr("Accept as finding"), section);
    accept->setObjectName("AcceptCandidate");
    accept->setToolTip(tr("Adds the chosen candidate to the findings"));
    auto* reject = new QPushButton(tr("Reject"), section);
    reject->setObjectName("RejectCandidate");
    reject->setToolTip(tr("Hides the chosen candidate (kept in the file, marked rejected)"));
    buttons->addWidget(accept);
    buttons->addWidget(reject);
    acceptButton_ = accept;
    rejectButton_ = reject;
    section->contentLayout()->addLayout(buttons);
    status_ = new QLabel(section);
    status_->setWordWrap(true);
    section->contentLayout()->addWidget(status_);
    connect(table_, &QTableWidget::itemSelectionChanged, this, [this] { goToChosen(); });
    connect(accept, &QPushButton::clicked, this, [this] { review(kAccepted); });
    connect(reject, &QPushButton::clicked, this, [this] { review(kRejected); });
    return section;
  }

  /// For scripts: "ChooseCandidate" = a candidate's label (its row is selected, as a click on
  /// it does), "ReviewCandidate" = accept | reject (the button is clicked).
  bool setExtraParameter(const QString& name, const QString& value) override
  {
    if (!table_)
    {
      return false;
    }
    if (name == QLatin1String("ChooseCandidate"))
    {
      for (int row = 0; row < table_->rowCount(); ++row)
      {
        if (table_->item(row, 0)->text().section(QLatin1Char(' '), 0, 0) == value)
        {
          table_->selectRow(row);
          return true;
        }
      }
      return false;
    }
    if (name == QLatin1String("ReviewCandidate") &&
        (value == QLatin1String("accept") || value == QLatin1String("reject")))
    {
      (value == QLatin1String("accept") ? acceptButton_ : rejectButton_)->click();
      return true;
    }
    return false;
  }

  void sceneLoaded() override
  {
    // The last candidates node made by this module (its ring glyph tells) is listed again.
    shown_ = nullptr;
    vtkTubularScene* scene = context_->scene();
    for (int i = 0; i < scene->GetNumberOfNodes(); ++i)
    {
      auto* node = vtkTubularMarkupsNode::SafeDownCast(scene->GetNthNode(i));
      const char* glyph = node ? node->GetAttribute("Display.Glyph") : nullptr;
      if (glyph && std::string(glyph) == "ring")
      {
        shown_ = node;
      }
    }
    refreshList();
  }

private:
  static bool startsWith(const char* text, const char* prefix)
  {
    return text && std::string(text).rfind(prefix, 0) == 0;
  }

  // The rows: the candidates not rejected, in their rank order; a row keeps its point's index.
  void refreshList()
  {
    if (!table_)
    {
      return;
    }
    const QSignalBlocker blocker(table_);
    table_->setRowCount(0);
    rows_.clear();
    if (!shown_ || !shown_->GetScene())
    {
      status_->setText(tr("No candidates yet: run the module on a colon."));
      return;
    }
    int accepted = 0, rejected = 0;
    for (int i = 0; i < shown_->GetNumberOfControlPoints(); ++i)
    {
      const char* description = shown_->GetNthControlPointDescription(i);
      if (startsWith(description, kRejected))
      {
        ++rejected;
        continue;
      }
      accepted += startsWith(description, kAccepted);
      const QString text = QString::fromUtf8(description ? description : "");
      // "size 8.1 mm, height 2.4 mm, score 0.91"
      const auto value = [&text](const QString& key)
      {
        const int at = text.indexOf(key + " ");
        return at < 0 ? QString()
                      : text.mid(at + key.size() + 1)
                            .section(QLatin1Char(' '), 0, 0)
                            .remove(QLatin1Char(','));
      };
      const int row = table_->rowCount();
      table_->insertRow(row);
      const QString rank = QString::fromUtf8(shown_->GetNthControlPointLabel(i)) +
                           (startsWith(description, kAccepted) ? tr(" (finding)") : QString());
      table_->setItem(row, 0, new QTableWidgetItem(rank));
      table_->setItem(row, 1, new QTableWidgetItem(value(QStringLiteral("size"))));
      table_->setItem(row, 2, new QTableWidgetItem(value(QStringLiteral("height"))));
      table_->setItem(row, 3, new QTableWidgetItem(value(QStringLiteral("score"))));
      rows_.push_back(i);
    }
    status_->setText(tr("%1 candidates listed; %2 accepted as findings, %3 rejected")
                         .arg(static_cast<int>(rows_.size()))
                         .arg(accepted)
                         .arg(rejected));
  }

  int chosenPoint() const
  {
    const int row = table_ ? table_->currentRow() : -1;
    return row >= 0 && row < static_cast<int>(rows_.size()) ? rows_[row] : -1;
  }

  void goToChosen()
  {
    const int point = chosenPoint();
    if (!shown_ || point < 0)
    {
      return;
    }
    double ras[3];
    shown_->GetNthControlPointPosition(point, ras);
    context_->goToSurfacePoint(
        ras, tr("Candidate %1: %2")
                 .arg(QString::fromUtf8(shown_->GetNthControlPointLabel(point)))
                 .arg(QString::fromUtf8(shown_->GetNthControlPointDescription(point))));
  }

  void review(const char* mark)
  {
    const int point = chosenPoint();
    if (!shown_ || point < 0)
    {
      status_->setText(tr("Choose a candidate in the list first."));
      return;
    }
    const std::string description = shown_->GetNthControlPointDescription(point);
    if (startsWith(description.c_str(), kAccepted) || startsWith(description.c_str(), kRejected))
    {
      status_->setText(tr("That candidate was reviewed already."));
      return;
    }
    if (std::string(mark) == kAccepted)
    {
      double ras[3];
      shown_->GetNthControlPointPosition(point, ras);
      context_->addFindingAt(
          ras, "Candidate " + std::string(shown_->GetNthControlPointLabel(point)), description);
    }
    const int row = table_->currentRow();
    shown_->SetNthControlPointDescription(point, (std::string(mark) + description).c_str());
    refreshList();
    if (table_->rowCount() > 0)
    {
      table_->selectRow(std::min(row, table_->rowCount() - 1));
    }
    context_->requestRender();
  }

  QTableWidget* table_ = nullptr;
  QPushButton* acceptButton_ = nullptr;
  QPushButton* rejectButton_ = nullptr;
  QLabel* status_ = nullptr;
  vtkWeakPointer<vtkTubularMarkupsNode> shown_;
  std::vector<int> rows_;
};

} // namespace tubular::workbench

#include "qTubularPolypCandidatesModule.moc"
