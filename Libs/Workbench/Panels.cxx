#include "Panels.h"

#include "Views.h"

#include "Scene/vtkTubularNode.h"
#include "Scene/vtkTubularParameterNode.h"
#include "Scene/vtkTubularScene.h"

#include <QCheckBox>
#include <QCoreApplication>
#include <QDoubleSpinBox>
#include <QEventLoop>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QTabWidget>
#include <QTableWidget>
#include <QTextBrowser>
#include <QThread>
#include <QTimer>
#include <QToolButton>
#include <QVBoxLayout>

#include <vtkSmartPointer.h>

#include <cmath>

namespace tubular::workbench
{

// ---------------------------------------------------------------------------------------------

QTableWidget* makeResultList(const QString& objectName, const QStringList& headers,
                             int minimumHeight, QWidget* parent)
{
  auto* table = new QTableWidget(0, static_cast<int>(headers.size()), parent);
  table->setObjectName(objectName);
  table->setHorizontalHeaderLabels(headers);
  table->horizontalHeader()->setStretchLastSection(true);
  table->verticalHeader()->hide();
  table->setSelectionBehavior(QAbstractItemView::SelectRows);
  table->setSelectionMode(QAbstractItemView::SingleSelection);
  table->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table->setMinimumHeight(minimumHeight);
  return table;
}

CollapsibleSection::CollapsibleSection(const QString& title, bool collapsed, QWidget* parent)
    : QWidget(parent)
{
  auto* outer = new QVBoxLayout(this);
  outer->setContentsMargins(0, 2, 0, 2);
  outer->setSpacing(0);
  button_ = new QToolButton(this);
  button_->setText(title);
  button_->setCheckable(true);
  button_->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
  button_->setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
  QFont bold = button_->font();
  bold.setBold(true);
  button_->setFont(bold);
  content_ = new QWidget(this);
  layout_ = new QVBoxLayout(content_);
  layout_->setContentsMargins(8, 4, 4, 4);
  outer->addWidget(button_);
  outer->addWidget(content_);
  connect(button_, &QToolButton::toggled, this, [this](bool open) { setCollapsed(!open); });
  setCollapsed(collapsed);
}

void CollapsibleSection::setCollapsed(bool collapsed)
{
  button_->blockSignals(true);
  button_->setChecked(!collapsed);
  button_->blockSignals(false);
  button_->setArrowType(collapsed ? Qt::RightArrow : Qt::DownArrow);
  content_->setVisible(!collapsed);
}

bool CollapsibleSection::collapsed() const
{
  return !content_->isVisible();
}

// ---------------------------------------------------------------------------------------------

NodeSelector::NodeSelector(const QString& types, bool output, bool optional, QWidget* parent)
    : QComboBox(parent), types_(types.split('|')), output_(output), optional_(optional)
{
  setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
  setMinimumContentsLength(14);
}

void NodeSelector::setScene(vtkTubularScene* scene)
{
  scene_ = scene;
  refresh();
}

bool NodeSelector::accepts(vtkTubularNode* node) const
{
  return node && types_.contains(QString::fromUtf8(node->GetNodeTagName()));
}

void NodeSelector::refresh()
{
  const QString selected = currentData().toString();
  const bool hadNodes = count() > (output_ || optional_ ? 1 : 0);
  blockSignals(true);
  clear();
  if (output_)
  {
    // An optional output is not written unless a node is chosen for it.
    addItem(optional_ ? tr("None") : tr("Create new %1").arg(types_.value(0)), QString());
  }
  else if (optional_)
  {
    addItem(tr("None"), QString());
  }
  QString newest;
  for (int i = 0; scene_ && i < scene_->GetNumberOfNodes(); ++i)
  {
    vtkTubularNode* node = scene_->GetNthNode(i);
    if (accepts(node))
    {
      addItem(QString::fromUtf8(node->GetName()), QString::fromUtf8(node->GetID()));
      newest = QString::fromUtf8(node->GetID());
    }
  }
  int index = findData(selected);
  if ((index < 0 || (selected.isEmpty() && !hadNodes)) && !output_ && !optional_)
  {
    index = findData(newest);
  }
  setCurrentIndex(std::max(0, index));
  blockSignals(false);
}

vtkTubularNode* NodeSelector::currentNode() const
{
  const QString id = currentData().toString();
  return scene_ && !id.isEmpty() ? scene_->GetNodeByID(id.toUtf8().constData()) : nullptr;
}

bool NodeSelector::setCurrentNode(vtkTubularNode* node)
{
  if (!node)
  {
    if (output_ || optional_)
    {
      setCurrentIndex(0);
      return true;
    }
    return false;
  }
  if (!accepts(node))
  {
    return false;
  }
  refresh();
  const int index = findData(QString::fromUtf8(node->GetID()));
  if (index < 0)
  {
    return false;
  }
  setCurrentIndex(index);
  return true;
}

// ---------------------------------------------------------------------------------------------

JobRunner::JobRunner(QObject* parent) : QObject(parent) {}

JobRunner::~JobRunner()
{
  if (thread_)
  {
    if (job_)
    {
      job_->cancel();
    }
    thread_->wait();
  }
}

void JobRunner::start(std::unique_ptr<Job> job, Module* module, vtkTubularScene* scene)
{
  job_ = std::move(job);
  module_ = module;
  scene_ = scene;
  cancelled_ = false;
  clock_.start();
  QPointer<JobRunner> self(this);
  job_->progress = [self](double fraction, const std::string& text)
  {
    const QString message = QString::fromStdString(text);
    QMetaObject::invokeMethod(
        self.data(),
        [self, fraction, message]
        {
          if (self)
          {
            emit self->progress(fraction, message);
          }
        },
        Qt::QueuedConnection);
  };
  Job* running = job_.get();
  auto result = std::make_shared<bool>(false);
  thread_ = QThread::create([running, result] { *result = running->execute(); });
  connect(thread_, &QThread::finished, this, [this, result] { done(*result); });
  emit started(module->name());
  thread_->start();
}

void JobRunner::cancel()
{
  if (job_)
  {
    cancelled_ = true;
    job_->cancel();
  }
}

void JobRunner::done(bool ok)
{
  thread_->wait();
  thread_->deleteLater();
  thread_ = nullptr;
  // The job stays ours (busy() stays true) until everybody has heard of its end, so that nothing
  // started from the events processed meanwhile can replace the scene under its results.
  Job* job = job_.get();
  Module* module = module_;
  const double seconds = clock_.elapsed() / 1000.0;
  std::vector<vtkTubularNode*> outputs;
  // On success the message is the job's warning (empty when there is none).
  QString error = QString::fromStdString(ok ? job->warning : job->error);
  const bool cancelled = cancelled_ && !ok;
  if (ok)
  {
    outputs = job->commit(scene_);
  }
  if (ok && module)
  {
    module->afterRun(outputs);
  }
  std::vector<vtkSmartPointer<vtkTubularNode>> held(outputs.begin(), outputs.end());
  emit finished(module ? module->name() : QString(), ok, cancelled, error, outputs, seconds);
  job_.reset();
  // Now that busy() is false: buttons refreshed while finished() was heard still saw the job.
  emit idle();
}

bool JobRunner::wait(double seconds)
{
  QElapsedTimer clock;
  clock.start();
  while (busy())
  {
    if (clock.elapsed() > seconds * 1000.0)
    {
      return false;
    }
    QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
    QThread::msleep(2);
  }
  QCoreApplication::processEvents();
  return true;
}

// ---------------------------------------------------------------------------------------------

ModulePanel::ModulePanel(Module* module, JobRunner* runner, QWidget* parent)
    : QWidget(parent), module_(module), runner_(runner), description_(module->description())
{
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);

  auto* help = new CollapsibleSection(tr("Help && Acknowledgement"), true, this);
  auto* tabs = new QTabWidget(help);
  auto* helpText = new QTextBrowser(tabs);
  helpText->setHtml(description_.help);
  helpText->setOpenExternalLinks(true);
  auto* thanks = new QTextBrowser(tabs);
  thanks->setHtml(description_.acknowledgement);
  tabs->addTab(helpText, tr("Help"));
  tabs->addTab(thanks, tr("Acknowledgement"));
  tabs->setMinimumHeight(160);
  help->contentLayout()->addWidget(tabs);
  layout->addWidget(help);

  const auto selectors = [this](const std::vector<Slot>& items, bool output, const QString& title,
                                std::vector<NodeSelector*>& into) -> CollapsibleSection*
  {
    if (items.empty())
    {
      return nullptr;
    }
    auto* section = new CollapsibleSection(title, false, this);
    auto* form = new QFormLayout();
    for (const Slot& slot : items)
    {
      auto* selector = new NodeSelector(slot.types, output, slot.optional, section);
      selector->setObjectName(module_->name() + "." + slot.label);
      selector->setToolTip(slot.types);
      form->addRow(slot.label + ":", selector);
      into.push_back(selector);
      connect(selector, QOverload<int>::of(&QComboBox::currentIndexChanged), this,
              [this] { updateButtons(); });
    }
    section->contentLayout()->addLayout(form);
    return section;
  };
  if (auto* section = selectors(description_.inputs, false, tr("Inputs"), inputs_))
  {
    layout->addWidget(section);
  }
  buildSettings(layout);
  if (auto* section = selectors(description_.outputs, true, tr("Outputs"), outputs_))
  {
    layout->addWidget(section);
  }

  progress_ = new QProgressBar(this);
  progress_->setRange(0, 1000);
  progress_->setValue(0);
  progress_->setTextVisible(true);
  progress_->setFormat(QString());
  layout->addWidget(progress_);
  auto* buttons = new QHBoxLayout();
  cancel_ = new QPushButton(tr("Cancel"), this);
  cancel_->setObjectName(module_->name() + ".Cancel");
  apply_ = new QPushButton(tr("Apply"), this);
  apply_->setObjectName(module_->name() + ".Apply");
  apply_->setDefault(true);
  buttons->addWidget(cancel_);
  buttons->addWidget(apply_, 1);
  layout->addLayout(buttons);
  status_ = new QLabel(this);
  status_->setObjectName(module_->name() + ".Status");
  status_->setWordWrap(true);
  status_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  layout->addWidget(status_);
  if (QWidget* extra = module_->createExtraPanel(this))
  {
    layout->addWidget(extra);
  }
  layout->addStretch(1);

  connect(apply_, &QPushButton::clicked, this,
          [this]
          {
            std::string error;
            if (!apply(error) && showError)
            {
              showError(module_->name(), QString::fromStdString(error));
            }
          });
  connect(cancel_, &QPushButton::clicked, this, [this] { runner_->cancel(); });
  connect(runner_, &JobRunner::started, this, &ModulePanel::onStarted);
  connect(runner_, &JobRunner::finished, this, &ModulePanel::onFinished);
  connect(runner_, &JobRunner::idle, this, &ModulePanel::updateButtons);
  connect(runner_, &JobRunner::progress, this,
          [this](double fraction, const QString& text)
          {
            if (running_)
            {
              progress_->setValue(static_cast<int>(std::lround(1000.0 * fraction)));
              progress_->setFormat(QStringLiteral("%p% ") + text);
            }
          });
  updateButtons();
}

void ModulePanel::buildSettings(QVBoxLayout* panel)
{
  // One collapsible section per group, in the order the settings name them.
  std::vector<std::pair<QString, QFormLayout*>> groups;
  const auto formOf = [&](const Setting& setting) -> QFormLayout*
  {
    const QString title = !setting.group.isEmpty() ? setting.group
                          : setting.advanced       ? tr("Advanced")
                                                   : tr("Parameters");
    for (auto& [name, form] : groups)
    {
      if (name == title)
      {
        return form;
      }
    }
    auto* section = new CollapsibleSection(title, setting.advanced, this);
    auto* form = new QFormLayout();
    section->contentLayout()->addLayout(form);
    panel->addWidget(section);
    groups.emplace_back(title, form);
    return form;
  };
  for (const Setting& setting : description_.settings)
  {
    QWidget* editor = nullptr;
    const QString name = setting.name;
    const auto store = [this, name](const QString& value)
    {
      if (!loading_ && scene_)
      {
        parameterNode()->SetParameter(name.toUtf8().constData(), value.toUtf8().constData());
      }
    };
    switch (setting.kind)
    {
    case Setting::Kind::Choice:
    {
      auto* box = new QComboBox(this);
      box->addItems(setting.choices);
      connect(box, &QComboBox::currentTextChanged, this, store);
      setters_[name] = [box](const QString& v)
      { box->setCurrentIndex(std::max(0, box->findText(v))); };
      editor = box;
      break;
    }
    case Setting::Kind::Boolean:
    {
      auto* box = new QCheckBox(this);
      connect(box, &QCheckBox::toggled, this,
              [store](bool on) { store(on ? QStringLiteral("true") : QStringLiteral("false")); });
      setters_[name] = [box](const QString& v) { box->setChecked(v == "true" || v == "1"); };
      editor = box;
      break;
    }
    case Setting::Kind::Number:
    {
      auto* box = new QDoubleSpinBox(this);
      box->setRange(setting.minimum, setting.maximum);
      box->setDecimals(setting.decimals);
      connect(box, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this,
              [store](double v) { store(QString::number(v, 'g', 12)); });
      setters_[name] = [box](const QString& v) { box->setValue(v.toDouble()); };
      editor = box;
      break;
    }
    case Setting::Kind::Integer:
    {
      auto* box = new QSpinBox(this);
      box->setRange(static_cast<int>(std::max(-2e9, setting.minimum)),
                    static_cast<int>(std::min(2e9, setting.maximum)));
      connect(box, QOverload<int>::of(&QSpinBox::valueChanged), this,
              [store](int v) { store(QString::number(v)); });
      setters_[name] = [box](const QString& v) { box->setValue(v.toInt()); };
      editor = box;
      break;
    }
    case Setting::Kind::Text:
    case Setting::Kind::Point:
    {
      auto* line = new QLineEdit(this);
      connect(line, &QLineEdit::editingFinished, this, [store, line] { store(line->text()); });
      setters_[name] = [line](const QString& v) { line->setText(v); };
      if (setting.kind == Setting::Kind::Point)
      {
        line->setPlaceholderText(tr("R, A, S (mm)"));
        auto* row = new QWidget(this);
        auto* h = new QHBoxLayout(row);
        h->setContentsMargins(0, 0, 0, 0);
        h->addWidget(line, 1);
        auto* pick = new QPushButton(tr("Pick"), row);
        pick->setToolTip(tr("Click in a slice view or on the 3D surface to take the point"));
        pick->setCheckable(true);
        h->addWidget(pick);
        connect(pick, &QPushButton::toggled, this,
                [this, line, store, pick](bool on)
                {
                  if (!on || !requestPoint)
                  {
                    return;
                  }
                  requestPoint(
                      [line, store, pick](const double ras[3])
                      {
                        const QString text = QStringLiteral("%1,%2,%3")
                                                 .arg(ras[0], 0, 'f', 2)
                                                 .arg(ras[1], 0, 'f', 2)
                                                 .arg(ras[2], 0, 'f', 2);
                        line->setText(text);
                        store(text);
                        pick->setChecked(false);
                      });
                });
        editors_[name] = line;
        line->setToolTip(setting.tooltip);
        row->setToolTip(setting.tooltip);
        formOf(setting)->addRow(setting.label + ":", row);
        continue;
      }
      editor = line;
      break;
    }
    }
    editor->setObjectName(module_->name() + "." + name);
    editor->setToolTip(setting.tooltip);
    editors_[name] = editor;
    formOf(setting)->addRow(setting.label + ":", editor);
  }
}

void ModulePanel::setScene(vtkTubularScene* scene)
{
  scene_ = scene;
  for (NodeSelector* selector : inputs_)
  {
    selector->setScene(scene);
  }
  for (NodeSelector* selector : outputs_)
  {
    selector->setScene(scene);
  }
  loadSettings();
  updateButtons();
}

void ModulePanel::refreshNodes()
{
  for (NodeSelector* selector : inputs_)
  {
    selector->refresh();
  }
  for (NodeSelector* selector : outputs_)
  {
    selector->refresh();
  }
  loadSettings();
  updateButtons();
}

vtkTubularParameterNode* ModulePanel::parameterNode()
{
  const std::string module = module_->name().toStdString();
  for (int i = 0; scene_ && i < scene_->GetNumberOfNodes(); ++i)
  {
    auto* node = vtkTubularParameterNode::SafeDownCast(scene_->GetNthNode(i));
    if (node && node->GetModuleName() && module == node->GetModuleName())
    {
      return node;
    }
  }
  vtkNew<vtkTubularParameterNode> node;
  node->SetName((module + "Parameters").c_str());
  node->SetModuleName(module.c_str());
  for (const Setting& setting : description_.settings)
  {
    if (!setting.defaultValue.isEmpty())
    {
      node->SetParameter(setting.name.toUtf8().constData(),
                         setting.defaultValue.toUtf8().constData());
    }
  }
  scene_->AddNode(node);
  return node;
}

void ModulePanel::loadSettings()
{
  loading_ = true;
  vtkTubularParameterNode* node = nullptr;
  const std::string module = module_->name().toStdString();
  for (int i = 0; scene_ && i < scene_->GetNumberOfNodes(); ++i)
  {
    auto* candidate = vtkTubularParameterNode::SafeDownCast(scene_->GetNthNode(i));
    if (candidate && candidate->GetModuleName() && module == candidate->GetModuleName())
    {
      node = candidate;
    }
  }
  for (const Setting& setting : description_.settings)
  {
    const char* value = node ? node->GetParameter(setting.name.toUtf8().constData()) : nullptr;
    setters_[setting.name](value ? QString::fromUtf8(value) : setting.defaultValue);
  }
  loading_ = false;
}

bool ModulePanel::setNode(const QString& slot, vtkTubularNode* node, std::string& error)
{
  std::vector<std::pair<QString, NodeSelector*>> all;
  for (size_t i = 0; i < inputs_.size(); ++i)
  {
    all.emplace_back(description_.inputs[i].label, inputs_[i]);
  }
  for (size_t i = 0; i < outputs_.size(); ++i)
  {
    all.emplace_back(description_.outputs[i].label, outputs_[i]);
  }
  QStringList names;
  for (auto& [label, selector] : all)
  {
    names << label;
    if (label.compare(slot, Qt::CaseInsensitive) == 0)
    {
      if (!selector->setCurrentNode(node))
      {
        error = module_->name().toStdString() + ": the node '" +
                (node ? std::string(node->GetName()) : std::string("None")) +
                "' does not fit the selector '" + slot.toStdString() + "' (" +
                selector->toolTip().toStdString() + ")";
        return false;
      }
      updateButtons();
      return true;
    }
  }
  error = module_->name().toStdString() + " has no node selector '" + slot.toStdString() +
          "'; it has: " + names.join(", ").toStdString();
  return false;
}

bool ModulePanel::setParameter(const QString& name, const QString& value, std::string& error)
{
  if (!setters_.contains(name))
  {
    if (module_->setExtraParameter(name, value))
    {
      return true;
    }
    QStringList names;
    for (const Setting& s : description_.settings)
    {
      names << s.name;
    }
    error = module_->name().toStdString() + " has no setting '" + name.toStdString() +
            "'; its settings are: " + names.join(", ").toStdString();
    return false;
  }
  parameterNode()->SetParameter(name.toUtf8().constData(), value.toUtf8().constData());
  loadSettings();
  return true;
}

QString ModulePanel::status() const
{
  return status_->text();
}

void ModulePanel::updateButtons()
{
  QString missing;
  for (size_t i = 0; i < inputs_.size(); ++i)
  {
    if (!description_.inputs[i].optional && !inputs_[i]->currentNode())
    {
      missing = tr("Select the input '%1' first").arg(description_.inputs[i].label);
      break;
    }
  }
  const bool busy = runner_->busy();
  apply_->setEnabled(!busy && missing.isEmpty());
  apply_->setToolTip(busy                ? tr("A module is running")
                     : missing.isEmpty() ? tr("Run the module")
                                         : missing);
  cancel_->setEnabled(running_);
}

bool ModulePanel::apply(std::string& error)
{
  if (runner_->busy())
  {
    error = "another module is running; wait for it or cancel it";
    return false;
  }
  if (!scene_)
  {
    error = "no scene";
    return false;
  }
  std::vector<vtkTubularNode*> inputs, outputs;
  for (NodeSelector* selector : inputs_)
  {
    inputs.push_back(selector->currentNode());
  }
  for (NodeSelector* selector : outputs_)
  {
    outputs.push_back(selector->currentNode());
  }
  std::unique_ptr<Job> job = module_->createJob(parameterNode(), inputs, outputs, error);
  if (!job)
  {
    return false;
  }
  running_ = true;
  runner_->start(std::move(job), module_, scene_);
  return true;
}

void ModulePanel::onStarted(const QString& module)
{
  if (module == module_->name() && running_)
  {
    progress_->setValue(0);
    progress_->setFormat(tr("Starting"));
    status_->setText(tr("Running"));
  }
  updateButtons();
}

void ModulePanel::onFinished(const QString& module, bool ok, bool cancelled, const QString& error,
                             const std::vector<vtkTubularNode*>& outputs, double seconds)
{
  if (module == module_->name() && running_)
  {
    running_ = false;
    if (ok)
    {
      progress_->setValue(1000);
      progress_->setFormat(tr("Completed"));
      status_->setText(
          error.isEmpty() ? tr("Completed (%1 s)").arg(seconds, 0, 'f', 1)
                          : tr("Completed (%1 s). Warning: %2").arg(seconds, 0, 'f', 1).arg(error));
      // The results become the selected outputs (as Slicer's "Create new" does).
      for (size_t i = 0; i < outputs_.size() && i < outputs.size(); ++i)
      {
        outputs_[i]->setCurrentNode(outputs[i]);
      }
    }
    else if (cancelled)
    {
      progress_->setValue(0);
      progress_->setFormat(tr("Cancelled"));
      status_->setText(tr("Cancelled; the scene is as it was"));
    }
    else
    {
      progress_->setFormat(tr("Completed with errors"));
      status_->setText(tr("Completed with errors: %1").arg(error));
      if (showError)
      {
        showError(module_->name(), error);
      }
    }
  }
  updateButtons();
}

} // namespace tubular::workbench
