// Python's headers name a struct member "slots", which Qt defines as a macro.
#pragma push_macro("slots")
#undef slots
#include <vtkPython.h>
#pragma pop_macro("slots")

#include "PythonConsole.h"

#include "vtkTubularWorkbenchBridge.h"

#include <QFile>
#include <QFontDatabase>
#include <QHBoxLayout>
#include <QKeyEvent>
#include <QLabel>
#include <QLineEdit>
#include <QPlainTextEdit>
#include <QScrollBar>
#include <QVBoxLayout>

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkNew.h>
#pragma push_macro("slots")
#undef slots
#include <vtkPythonInteractiveInterpreter.h>
#include <vtkPythonInterpreter.h>
#include <vtkPythonUtil.h>
#pragma pop_macro("slots")
#include <vtkSmartPointer.h>

#include <iostream>

namespace tubular::workbench
{

struct PythonConsole::Private
{
  vtkSmartPointer<vtkPythonInteractiveInterpreter> console;
  vtkSmartPointer<vtkPythonInterpreter> interpreter;
  vtkNew<vtkCallbackCommand> output;
  bool more = false;
};

PythonConsole::PythonConsole(QWidget* parent) : QWidget(parent), d(new Private)
{
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  output_ = new QPlainTextEdit(this);
  output_->setObjectName("PythonConsoleOutput");
  output_->setReadOnly(true);
  output_->setMaximumBlockCount(20000);
  const QFont mono = QFontDatabase::systemFont(QFontDatabase::FixedFont);
  output_->setFont(mono);
  layout->addWidget(output_, 1);
  auto* row = new QHBoxLayout();
  prompt_ = new QLabel(">>>", this);
  prompt_->setFont(mono);
  input_ = new QLineEdit(this);
  input_->setObjectName("PythonConsoleInput");
  input_->setFont(mono);
  input_->installEventFilter(this);
  row->addWidget(prompt_);
  row->addWidget(input_, 1);
  layout->addLayout(row);
  connect(input_, &QLineEdit::returnPressed, this, &PythonConsole::enter);
  input_->setEnabled(false);
  input_->setPlaceholderText(tr("Python starts after the window is shown"));
}

PythonConsole::~PythonConsole()
{
  if (d->interpreter)
  {
    d->interpreter->RemoveObserver(d->output);
  }
  delete d;
}

void PythonConsole::onOutput(vtkObject*, unsigned long event, void* client, void* data)
{
  auto* self = static_cast<PythonConsole*>(client);
  const char* text = static_cast<const char*>(data);
  if (text)
  {
    self->append(QString::fromUtf8(text), event == vtkCommand::ErrorEvent);
  }
}

bool PythonConsole::initialize(vtkTubularWorkbenchBridge* bridge, const QString& pythonPath,
                               std::string& error)
{
  if (initialized_)
  {
    return true;
  }
  vtkPythonInterpreter::SetRedirectOutput(true);
  vtkPythonInterpreter::Initialize(0);
  if (!pythonPath.isEmpty())
  {
    vtkPythonInterpreter::PrependPythonPath(pythonPath.toUtf8().constData());
  }
  d->interpreter = vtkSmartPointer<vtkPythonInterpreter>::New();
  d->output->SetClientData(this);
  d->output->SetCallback(&PythonConsole::onOutput);
  d->interpreter->AddObserver(vtkCommand::SetOutputEvent, d->output);
  d->interpreter->AddObserver(vtkCommand::ErrorEvent, d->output);
  d->console = vtkSmartPointer<vtkPythonInteractiveInterpreter>::New();
  {
    vtkPythonScopeGilEnsurer gil(true);
    PyObject* module = PyImport_ImportModule("tubularshape.workbench");
    if (!module)
    {
      PyErr_Print();
      error = "the Python package tubularshape could not be imported from '" +
              pythonPath.toStdString() + "'";
      return false;
    }
    PyObject* object = vtkPythonUtil::GetObjectFromPointer(bridge);
    PyObject* result = PyObject_CallMethod(module, "_attach", "O", object);
    Py_XDECREF(result);
    Py_XDECREF(object);
    Py_DECREF(module);
    if (!result)
    {
      PyErr_Print();
      error = "the application could not be handed to Python";
      return false;
    }
  }
  d->console->Push("import vtk\n");
  d->console->Push("import tubularshape\n");
  d->console->Push("import tubularshape.workbench as workbench\n");
  d->console->Push("from tubularshape import workbench as wb\n");
  initialized_ = true;
  input_->setEnabled(true);
  input_->setPlaceholderText(QString());
  append(tr("Python %1. The application: tubularshape.workbench (also 'wb'); "
            "wb.scene() is the scene the window shows.\n")
             .arg(QString::fromUtf8(Py_GetVersion()).section(' ', 0, 0)),
         false);
  return true;
}

bool PythonConsole::push(const QString& line)
{
  if (!initialized_)
  {
    append(tr("Python is not running\n"), true);
    return false;
  }
  append((d->more ? "... " : ">>> ") + line + "\n", false);
  if (!line.trimmed().isEmpty() && (history_.isEmpty() || history_.last() != line))
  {
    history_.append(line);
  }
  historyIndex_ = history_.size();
  d->more = d->console->Push(line.toUtf8().constData());
  prompt_->setText(d->more ? "..." : ">>>");
  return d->more;
}

void PythonConsole::enter()
{
  const QString line = input_->text();
  input_->clear();
  push(line);
}

int PythonConsole::runScript(const QString& path, const QStringList& arguments, bool& exited)
{
  exited = false;
  QFile file(path);
  if (!file.open(QIODevice::ReadOnly))
  {
    const QString message =
        tr("--python-script: cannot read '%1': %2\n").arg(path, file.errorString());
    append(message, true);
    std::cerr << message.toStdString();
    return 1;
  }
  const QByteArray source = file.readAll();
  append(tr("Running %1\n").arg(path), false);
  vtkPythonScopeGilEnsurer gil(true);
  PyObject* sys = PyImport_ImportModule("sys");
  PyObject* argv = PyList_New(0);
  for (const QString& item : QStringList(path) + arguments)
  {
    PyObject* text = PyUnicode_FromString(item.toUtf8().constData());
    PyList_Append(argv, text);
    Py_DECREF(text);
  }
  PyObject_SetAttrString(sys, "argv", argv);
  Py_DECREF(argv);
  Py_DECREF(sys);
  PyObject* globals = PyDict_New();
  PyDict_SetItemString(globals, "__builtins__", PyEval_GetBuiltins());
  PyObject* name = PyUnicode_FromString("__main__");
  PyDict_SetItemString(globals, "__name__", name);
  Py_DECREF(name);
  PyObject* file_ = PyUnicode_FromString(path.toUtf8().constData());
  PyDict_SetItemString(globals, "__file__", file_);
  Py_DECREF(file_);
  int status = 0;
  // Compiled as Python compiles a file: from its bytes (a C string would end at the first NUL
  // byte and run what comes before it), so that what Python refuses is refused.
  PyObject* bytes = PyBytes_FromStringAndSize(source.constData(), source.size());
  PyObject* compile = PyDict_GetItemString(PyEval_GetBuiltins(), "compile"); // borrowed
  PyObject* code = bytes && compile ? PyObject_CallFunction(compile, "Oss", bytes,
                                                            path.toUtf8().constData(), "exec")
                                    : nullptr;
  Py_XDECREF(bytes);
  if (!code)
  {
    // Refused whole (null bytes, a syntax error): said with the script's name after Python's
    // reason.
    PyErr_Print();
    const QString message =
        "script '" + path + "' was not run: Python cannot compile it (the reason is above)\n";
    append(message, true);
    std::cerr << message.toStdString();
    Py_DECREF(globals);
    PyRun_SimpleString("import sys\nsys.stdout.flush()\nsys.stderr.flush()\n");
    return 1;
  }
  PyObject* result = PyEval_EvalCode(code, globals, globals);
  Py_XDECREF(code);
  if (result)
  {
    Py_DECREF(result);
  }
  else if (PyErr_ExceptionMatches(PyExc_SystemExit))
  {
    exited = true;
    PyObject *type = nullptr, *value = nullptr, *traceback = nullptr;
    PyErr_Fetch(&type, &value, &traceback);
    PyErr_NormalizeException(&type, &value, &traceback);
    PyObject* exitCode = value ? PyObject_GetAttrString(value, "code") : nullptr;
    if (!exitCode || exitCode == Py_None)
    {
      status = 0;
    }
    else if (PyLong_Check(exitCode))
    {
      status = static_cast<int>(PyLong_AsLong(exitCode));
    }
    else
    {
      PyObject* text = PyObject_Str(exitCode);
      if (text)
      {
        const QString message = QString::fromUtf8(PyUnicode_AsUTF8(text)) + "\n";
        append(message, true);
        std::cerr << message.toStdString();
        Py_DECREF(text);
      }
      status = 1;
    }
    Py_XDECREF(exitCode);
    Py_XDECREF(type);
    Py_XDECREF(value);
    Py_XDECREF(traceback);
    PyErr_Clear();
  }
  else
  {
    PyErr_Print(); // the traceback, through sys.stderr: the console and the terminal
    status = 1;
  }
  Py_DECREF(globals);
  PyRun_SimpleString("import sys\nsys.stdout.flush()\nsys.stderr.flush()\n");
  return status;
}

QString PythonConsole::outputText() const
{
  return output_->toPlainText();
}

QStringList PythonConsole::completions(const QString& prefix)
{
  QStringList found;
  if (!initialized_)
  {
    return found;
  }
  vtkPythonScopeGilEnsurer gil(true);
  auto* locals = static_cast<PyObject*>(d->console->GetInteractiveConsoleLocalsPyObject());
  PyObject* module = PyImport_ImportModule("rlcompleter");
  PyObject* completer =
      module && locals ? PyObject_CallMethod(module, "Completer", "O", locals) : nullptr;
  for (int i = 0; completer && i < 500; ++i)
  {
    PyObject* item =
        PyObject_CallMethod(completer, "complete", "si", prefix.toUtf8().constData(), i);
    if (!item || item == Py_None)
    {
      Py_XDECREF(item);
      break;
    }
    found << QString::fromUtf8(PyUnicode_AsUTF8(item));
    Py_DECREF(item);
  }
  if (PyErr_Occurred())
  {
    PyErr_Clear(); // a failed completion completes nothing
  }
  Py_XDECREF(completer);
  Py_XDECREF(module);
  found.removeDuplicates();
  return found;
}

void PythonConsole::complete()
{
  const QString text = input_->text();
  const int cursor = input_->cursorPosition();
  int start = cursor;
  while (start > 0 &&
         (text[start - 1].isLetterOrNumber() || text[start - 1] == '_' || text[start - 1] == '.'))
  {
    --start;
  }
  const QString prefix = text.mid(start, cursor - start);
  if (prefix.isEmpty())
  {
    input_->insert("    "); // Tab where there is no name to complete indents
    return;
  }
  const QStringList found = completions(prefix);
  if (found.isEmpty())
  {
    return;
  }
  QString common = found.first();
  for (const QString& candidate : found)
  {
    int n = 0;
    while (n < common.size() && n < candidate.size() && common[n] == candidate[n])
    {
      ++n;
    }
    common.truncate(n);
  }
  if (found.size() > 1)
  {
    append(found.join("  ") + "\n", false);
  }
  input_->setText(text.left(start) + common + text.mid(cursor));
  input_->setCursorPosition(start + common.size());
}

void PythonConsole::append(const QString& text, bool error)
{
  QTextCursor cursor = output_->textCursor();
  cursor.movePosition(QTextCursor::End);
  QTextCharFormat format;
  format.setForeground(error ? QColor(0xC0, 0x10, 0x10) : output_->palette().color(QPalette::Text));
  cursor.insertText(text, format);
  output_->setTextCursor(cursor);
  output_->verticalScrollBar()->setValue(output_->verticalScrollBar()->maximum());
}

bool PythonConsole::eventFilter(QObject* watched, QEvent* event)
{
  if (watched == input_ && event->type() == QEvent::KeyPress)
  {
    auto* key = static_cast<QKeyEvent*>(event);
    if (key->key() == Qt::Key_Tab)
    {
      complete();
      return true;
    }
    if (key->key() == Qt::Key_Up && !history_.isEmpty())
    {
      historyIndex_ = std::max(0, historyIndex_ - 1);
      input_->setText(history_.value(historyIndex_));
      return true;
    }
    if (key->key() == Qt::Key_Down && !history_.isEmpty())
    {
      historyIndex_ = std::min(static_cast<int>(history_.size()), historyIndex_ + 1);
      input_->setText(history_.value(historyIndex_));
      return true;
    }
  }
  return QWidget::eventFilter(watched, event);
}

} // namespace tubular::workbench
