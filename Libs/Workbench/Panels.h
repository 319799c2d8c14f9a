#pragma once

// Module panels as Slicer lays them out: "Help & Acknowledgement" (collapsed), Inputs,
// Parameters, Advanced (collapsed), Outputs, then a progress bar, Cancel and Apply, and a status
// line ("Completed (3.2 s)", "Completed with errors", "Cancelled"). The runner executes one job
// at a time on a worker thread.

#include "WorkbenchModule.h"

#include <QComboBox>
#include <QElapsedTimer>
#include <QMap>
#include <QPointer>
#include <QWidget>

#include <atomic>
#include <functional>
#include <memory>
#include <vector>

class QLabel;
class QTableWidget;
class QProgressBar;
class QPushButton;
class QThread;
class QToolButton;
class QVBoxLayout;
class vtkTubularNode;
class vtkTubularParameterNode;
class vtkTubularScene;

namespace tubular::workbench
{

/// A titled section that folds away (ctkCollapsibleButton's look: an arrow and a bold title).
class CollapsibleSection : public QWidget
{
  Q_OBJECT
public:
  CollapsibleSection(const QString& title, bool collapsed, QWidget* parent = nullptr);
  QVBoxLayout* contentLayout() const { return layout_; }
  void setCollapsed(bool collapsed);
  bool collapsed() const;

private:
  QToolButton* button_ = nullptr;
  QWidget* content_ = nullptr;
  QVBoxLayout* layout_ = nullptr;
};

/// A read-only list of a module's results (candidates, registered points): whole rows chosen
/// one at a time, the last column stretched, no row numbers.
QTableWidget* makeResultList(const QString& objectName, const QStringList& headers,
                             int minimumHeight, QWidget* parent);

/// A node selector (qMRMLNodeComboBox): the scene's nodes of some types; an output selector
/// starts with "Create new <type>".
class NodeSelector : public QComboBox
{
  Q_OBJECT
public:
  NodeSelector(const QString& types, bool output, bool optional, QWidget* parent = nullptr);
  void setScene(vtkTubularScene* scene);
  /// Re-reads the scene's nodes, keeping the selection (an input with none takes the newest).
  void refresh();
  vtkTubularNode* currentNode() const;
  /// False when the node does not fit the selector's types.
  bool setCurrentNode(vtkTubularNode* node);
  bool accepts(vtkTubularNode* node) const;

private:
  QStringList types_;
  bool output_ = false;
  bool optional_ = false;
  vtkTubularScene* scene_ = nullptr;
};

/// Runs jobs on a worker thread, one at a time; commits their results on the GUI thread.
class JobRunner : public QObject
{
  Q_OBJECT
public:
  explicit JobRunner(QObject* parent = nullptr);
  ~JobRunner() override;
  bool busy() const { return job_ != nullptr; }
  /// Starts `job` for `module`; the results go into `scene` when it succeeds.
  void start(std::unique_ptr<Job> job, Module* module, vtkTubularScene* scene);
  void cancel();
  /// Processes events until the job in progress has ended (false after `seconds`).
  bool wait(double seconds);

signals:
  void started(const QString& module);
  void progress(double fraction, const QString& text);
  /// `outputs` are in the scene when `ok`.
  void finished(const QString& module, bool ok, bool cancelled, const QString& error,
                const std::vector<vtkTubularNode*>& outputs, double seconds);
  /// After finished(), once the runner is free again (busy() is false).
  void idle();

private:
  void done(bool ok);
  std::unique_ptr<Job> job_;
  Module* module_ = nullptr;
  vtkTubularScene* scene_ = nullptr;
  QThread* thread_ = nullptr;
  std::atomic<bool> cancelled_{false};
  QElapsedTimer clock_;
};

/// The panel of a loadable module, built from its Description and bound to its parameter node.
class ModulePanel : public QWidget
{
  Q_OBJECT
public:
  ModulePanel(Module* module, JobRunner* runner, QWidget* parent = nullptr);
  Module* module() const { return module_; }
  void setScene(vtkTubularScene* scene);
  void refreshNodes();
  /// The module's parameter node in the scene (made on first use, named "<Module>Parameters").
  vtkTubularParameterNode* parameterNode();
  bool setNode(const QString& slot, vtkTubularNode* node, std::string& error);
  bool setParameter(const QString& name, const QString& value, std::string& error);
  QString status() const;
  /// As the Apply button: starts a run (false with `error` when it cannot start).
  bool apply(std::string& error);
  /// Called for a point setting's "Pick" button: the application calls `deliver` with the RAS
  /// point of the next click in a view.
  std::function<void(std::function<void(const double ras[3])> deliver)> requestPoint;
  /// Shows the logic's error message (the application decides how).
  std::function<void(const QString& title, const QString& text)> showError;

private:
  void buildSettings(QVBoxLayout* panel);
  void loadSettings();
  void updateButtons();
  void onStarted(const QString& module);
  void onFinished(const QString& module, bool ok, bool cancelled, const QString& error,
                  const std::vector<vtkTubularNode*>& outputs, double seconds);

  Module* module_ = nullptr;
  JobRunner* runner_ = nullptr;
  vtkTubularScene* scene_ = nullptr;
  Description description_;
  std::vector<NodeSelector*> inputs_;
  std::vector<NodeSelector*> outputs_;
  QMap<QString, QWidget*> editors_;
  QMap<QString, std::function<void(const QString&)>> setters_;
  QPushButton* apply_ = nullptr;
  QPushButton* cancel_ = nullptr;
  QProgressBar* progress_ = nullptr;
  QLabel* status_ = nullptr;
  bool running_ = false;
  bool loading_ = false;
};

} // namespace tubular::workbench
