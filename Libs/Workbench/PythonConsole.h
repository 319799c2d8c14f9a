#pragma once

// The Python console dock: CPython through vtkPythonInteractiveInterpreter, with history
// (Up/Down), multi-line blocks ("..." prompt), output and tracebacks shown (tracebacks in red).
// The same interpreter runs --python-script files.

#include <QStringList>
#include <QWidget>

#include <string>

class QLabel;
class QLineEdit;
class QPlainTextEdit;
class vtkObject;
class vtkTubularWorkbenchBridge;

namespace tubular::workbench
{

class PythonConsole : public QWidget
{
  Q_OBJECT
public:
  explicit PythonConsole(QWidget* parent = nullptr);
  ~PythonConsole() override;

  /// Starts CPython (once): `pythonPath` first on sys.path, tubularshape imported, the live
  /// application attached as tubularshape.workbench. False with `error` when it fails.
  bool initialize(vtkTubularWorkbenchBridge* bridge, const QString& pythonPath, std::string& error);
  bool initialized() const { return initialized_; }
  /// Runs one line as if typed (blocks take several). Returns true when more input is needed.
  bool push(const QString& line);
  /// Runs a script in a fresh __main__ namespace with sys.argv = [path] + arguments. Returns
  /// 0, the code given to sys.exit(), or 1 after an uncaught exception (traceback on stderr
  /// and in the console). `exited` tells whether the script called sys.exit().
  int runScript(const QString& path, const QStringList& arguments, bool& exited);
  QString outputText() const;
  /// The completions of the name before the cursor (Tab), as Python's rlcompleter finds them in
  /// the console's namespace.
  QStringList completions(const QString& prefix);
  /// Completes the input line as Tab does: the common part of the completions, the choices
  /// listed when there are several.
  void complete();
  QLineEdit* input() const { return input_; }

protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

private:
  void append(const QString& text, bool error);
  void enter();
  static void onOutput(vtkObject* caller, unsigned long event, void* client, void* data);

  QPlainTextEdit* output_ = nullptr;
  QLineEdit* input_ = nullptr;
  QLabel* prompt_ = nullptr;
  QStringList history_;
  int historyIndex_ = 0;
  bool initialized_ = false;
  struct Private;
  Private* d = nullptr;
};

} // namespace tubular::workbench
