#include "CliModules.h"

#include "CLI/CliModule.h"
#include "LogicJob.h"
#include "Scene/SceneStorage.h"
#include "Scene/vtkTubularNode.h"
#include "Scene/vtkTubularParameterNode.h"
#include "Scene/vtkTubularScene.h"
#include "Scene/vtkTubularTableNode.h"
#include "Scene/vtkTubularVolumeNode.h"

#include <vtkMatrix4x4.h>
#include <vtkWeakPointer.h>

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QProcess>
#include <QRegularExpression>
#include <QTemporaryDir>

#include <atomic>
#include <map>

namespace tubular::workbench
{

namespace
{

/// The node types a CLI parameter exchanges, or "" when it is not a node (a path, a number).
QString nodeTypesOf(const cli::CliParameter& p)
{
  if (p.tag == "image")
  {
    return p.type == "label" ? QStringLiteral("LabelMap") : QStringLiteral("Volume|LabelMap");
  }
  if (p.tag == "geometry")
  {
    return QStringLiteral("Model|ShapeModel|PlateSet");
  }
  if (p.tag == "table")
  {
    return QStringLiteral("Table");
  }
  if (p.tag == "pointfile")
  {
    return QStringLiteral("Markups");
  }
  return {};
}

std::string extensionOf(const cli::CliParameter& p)
{
  if (!p.fileExtensions.empty() && !p.fileExtensions.front().empty())
  {
    return p.fileExtensions.front();
  }
  if (p.tag == "image")
  {
    return ".nrrd";
  }
  if (p.tag == "table")
  {
    return ".csv";
  }
  if (p.tag == "pointfile")
  {
    return ".mrk.json";
  }
  return ".vtp";
}

/// Replaces the data of `to` by that of `from` (nodes of one kind); false for kinds that differ.
bool copyNodeData(vtkTubularNode* from, vtkTubularNode* to)
{
  if (auto* model = vtkTubularModelNode::SafeDownCast(to))
  {
    auto* source = vtkTubularModelNode::SafeDownCast(from);
    if (!source)
    {
      return false;
    }
    model->SetAndObservePolyData(source->GetPolyData());
    return true;
  }
  if (auto* volume = vtkTubularVolumeNode::SafeDownCast(to))
  {
    auto* source = vtkTubularVolumeNode::SafeDownCast(from);
    if (!source)
    {
      return false;
    }
    vtkNew<vtkMatrix4x4> matrix;
    source->GetIJKToRASMatrix(matrix);
    volume->SetAndObserveImageData(source->GetImageData());
    volume->SetIJKToRASMatrix(matrix);
    return true;
  }
  if (auto* markups = vtkTubularMarkupsNode::SafeDownCast(to))
  {
    auto* source = vtkTubularMarkupsNode::SafeDownCast(from);
    return source && commitMarkups(markups->GetScene(), source, markups, "") == markups;
  }
  if (auto* table = vtkTubularTableNode::SafeDownCast(to))
  {
    auto* source = vtkTubularTableNode::SafeDownCast(from);
    if (!source)
    {
      return false;
    }
    table->SetAndObserveTable(source->GetTable());
    return true;
  }
  return false;
}

class CliJob : public Job
{
public:
  QString program;
  QStringList arguments;
  std::unique_ptr<QTemporaryDir> folder;
  QString returnFile;
  struct Output
  {
    std::string path;
    std::string tag;
    std::string label;
    // The chosen existing node (weak: it may be deleted while the process runs), or none.
    vtkWeakPointer<vtkTubularNode> target;
    vtkSmartPointer<vtkTubularNode> read; // the file, read on the worker thread
  };
  std::vector<Output> outputs;
  std::string name;
  std::atomic<bool> cancelled{false};

  bool execute() override
  {
    QProcess process;
    process.setProcessChannelMode(QProcess::SeparateChannels);
    process.start(program, arguments);
    if (!process.waitForStarted(10000))
    {
      error = name + ": could not start '" + program.toStdString() +
              "': " + process.errorString().toStdString();
      return false;
    }
    QByteArray pending, errors;
    const QRegularExpression progressTag(
        "<filter-progress>\\s*([0-9.eE+-]+)\\s*</filter-progress>");
    const QRegularExpression commentTag("<filter-comment>\\s*(.*?)\\s*</filter-comment>");
    QString comment = QStringLiteral("running");
    bool terminated = false;
    while (process.state() != QProcess::NotRunning)
    {
      process.waitForReadyRead(100);
      pending += process.readAllStandardOutput();
      errors += process.readAllStandardError();
      int newline;
      while ((newline = pending.indexOf('\n')) >= 0)
      {
        const QString line = QString::fromUtf8(pending.left(newline));
        pending.remove(0, newline + 1);
        const auto c = commentTag.match(line);
        if (c.hasMatch())
        {
          comment = c.captured(1);
        }
        const auto m = progressTag.match(line);
        if (m.hasMatch() && progress)
        {
          progress(m.captured(1).toDouble(), comment.toStdString());
        }
      }
      if (cancelled && !terminated)
      {
        process.terminate(); // the CLIs clean up their temporary outputs on SIGTERM
        terminated = true;
        if (!process.waitForFinished(5000))
        {
          process.kill();
        }
      }
    }
    process.waitForFinished(-1);
    errors += process.readAllStandardError();
    if (cancelled)
    {
      error = name + ": the run was cancelled; nothing was changed";
      return false;
    }
    if (process.exitStatus() != QProcess::NormalExit || process.exitCode() != 0)
    {
      QString text = QString::fromUtf8(errors).trimmed();
      if (text.size() > 2000)
      {
        text = "..." + text.right(2000);
      }
      error = name + " exited with status " + std::to_string(process.exitCode()) +
              (text.isEmpty() ? std::string() : ": " + text.toStdString());
      return false;
    }
    // Every output is read before any reaches the scene: a bad one leaves the scene as it was.
    for (Output& output : outputs)
    {
      if (!QFileInfo::exists(QString::fromStdString(output.path)))
      {
        error = name + ": the output '" + output.label + "' was not written";
        return false;
      }
      try
      {
        output.read = tubular::createNodeForTag(output.tag);
        tubular::readNodeData(output.read, output.path);
      }
      catch (const std::exception& e)
      {
        error = name + ": the output '" + output.label + "' could not be read: " + e.what();
        return false;
      }
    }
    QFile returned(returnFile);
    if (returned.open(QIODevice::ReadOnly))
    {
      report = QString::fromUtf8(returned.readAll()).toStdString();
    }
    return true;
  }

  void cancel() override { cancelled = true; }

  std::vector<vtkTubularNode*> commit(vtkTubularScene* scene) override
  {
    std::vector<vtkTubularNode*> nodes;
    for (const Output& output : outputs)
    {
      vtkTubularNode* target = output.target;
      if (target && target->GetScene() == scene && copyNodeData(output.read, target))
      {
        nodes.push_back(target);
        continue;
      }
      output.read->SetName(output.label.c_str());
      scene->AddNode(output.read);
      nodes.push_back(output.read);
    }
    return nodes;
  }
};

class CliAdapter : public Module
{
public:
  CliAdapter(QString name, QString program, std::string xml)
      : name_(std::move(name)), program_(std::move(program)), cli_(std::move(xml))
  {
  }

  QString name() const override { return name_; }
  QString category() const override { return QStringLiteral("Command line modules"); }

  Description description() const override
  {
    Description d;
    d.help = QStringLiteral("<p><b>%1</b> (version %2)</p><p>%3</p><p>This panel is generated from "
                            "the module's XML description; it runs <tt>%4</tt>.</p>")
                 .arg(QString::fromStdString(cli_.title()).toHtmlEscaped(),
                      QString::fromStdString(cli_.version()).toHtmlEscaped(),
                      QString::fromStdString(cli_.description()).toHtmlEscaped(),
                      program_.toHtmlEscaped());
    d.acknowledgement = QStringLiteral("A Slicer CLI module of TubularShape.");
    for (const cli::CliParameter& p : cli_.parameters())
    {
      const QString types = nodeTypesOf(p);
      const QString label = QString::fromStdString(p.label.empty() ? p.name : p.label);
      if (!types.isEmpty() && !p.multiple && (p.channel == "input" || p.channel == "output"))
      {
        Slot slot{label, types, p.index < 0};
        (p.channel == "input" ? d.inputs : d.outputs).push_back(slot);
        continue;
      }
      if (p.isReturnParameter() || p.multiple)
      {
        continue;
      }
      Setting s;
      s.name = QString::fromStdString(p.name);
      s.label = label;
      s.tooltip = QString::fromStdString(p.description);
      s.defaultValue = QString::fromStdString(p.defaultValue);
      s.group = QString::fromStdString(p.group);
      s.advanced = p.advanced;
      if (p.tag == "boolean")
      {
        s.kind = Setting::Kind::Boolean;
        if (s.defaultValue.isEmpty())
        {
          s.defaultValue = "false";
        }
      }
      else if (p.tag == "integer")
      {
        s.kind = Setting::Kind::Integer;
      }
      else if (p.tag == "double" || p.tag == "float")
      {
        s.kind = Setting::Kind::Number;
        s.decimals = 4;
      }
      else if (p.tag == "string-enumeration" || p.tag == "integer-enumeration")
      {
        s.kind = Setting::Kind::Choice;
        for (const std::string& e : p.elements)
        {
          s.choices << QString::fromStdString(e);
        }
      }
      else if (p.tag == "point" && !p.multiple)
      {
        s.kind = Setting::Kind::Point;
      }
      else
      {
        s.kind = Setting::Kind::Text;
      }
      if (p.minimum)
      {
        s.minimum = *p.minimum;
      }
      if (p.maximum)
      {
        s.maximum = *p.maximum;
      }
      d.settings.push_back(s);
    }
    return d;
  }

  std::unique_ptr<Job> createJob(vtkTubularParameterNode* parameters,
                                 const std::vector<vtkTubularNode*>& inputs,
                                 const std::vector<vtkTubularNode*>& outputs,
                                 std::string& error) override
  {
    auto job = std::make_unique<CliJob>();
    job->name = name_.toStdString();
    job->program = program_;
    job->folder = std::make_unique<QTemporaryDir>(QDir::tempPath() + "/TubularWorkbench-XXXXXX");
    if (!job->folder->isValid())
    {
      error = job->name + ": no temporary folder: " + job->folder->errorString().toStdString();
      return nullptr;
    }
    const std::string temp = job->folder->path().toStdString();
    std::map<int, QString> positional;
    QStringList flagged;
    size_t input = 0, output = 0;
    int fileNumber = 0;
    for (const cli::CliParameter& p : cli_.parameters())
    {
      const QString types = nodeTypesOf(p);
      QString value;
      if (!types.isEmpty() && !p.multiple && (p.channel == "input" || p.channel == "output"))
      {
        const std::string label = p.label.empty() ? p.name : p.label;
        const std::string path =
            temp + "/" + std::to_string(++fileNumber) + "-" + p.name + extensionOf(p);
        if (p.channel == "input")
        {
          vtkTubularNode* node = input < inputs.size() ? inputs[input] : nullptr;
          ++input;
          if (!node)
          {
            if (p.index >= 0)
            {
              error = job->name + ": the input '" + label + "' is not set";
              return nullptr;
            }
            continue;
          }
          try
          {
            tubular::writeNodeData(node, path);
          }
          catch (const std::exception& e)
          {
            error = job->name + ": the input '" + node->GetName() +
                    "' could not be written for the module: " + e.what();
            return nullptr;
          }
        }
        else
        {
          vtkTubularNode* node = output < outputs.size() ? outputs[output] : nullptr;
          ++output;
          if (!node && p.index < 0)
          {
            continue; // an optional output nobody asked for
          }
          std::string tag = types.section('|', 0, 0).toStdString();
          if (node)
          {
            tag = node->GetNodeTagName();
          }
          job->outputs.push_back({path, tag, label, node});
        }
        value = QString::fromStdString(path);
      }
      else if (p.isReturnParameter() || p.multiple)
      {
        continue;
      }
      else
      {
        const char* given = parameters ? parameters->GetParameter(p.name.c_str()) : nullptr;
        value = given ? QString::fromUtf8(given) : QString::fromStdString(p.defaultValue);
        if (p.tag == "boolean")
        {
          if (value == "true" || value == "1")
          {
            flagged << (p.longflag.empty() ? QString("-") + QString::fromStdString(p.flag)
                                           : QString("--") + QString::fromStdString(p.longflag));
          }
          continue;
        }
        if (value.isEmpty())
        {
          if (p.index >= 0)
          {
            error = job->name + ": the parameter '" + p.name + "' is not set";
            return nullptr;
          }
          continue;
        }
      }
      if (p.index >= 0)
      {
        positional[p.index] = value;
      }
      else if (!p.longflag.empty() || !p.flag.empty())
      {
        flagged << (p.longflag.empty() ? QString("-") + QString::fromStdString(p.flag)
                                       : QString("--") + QString::fromStdString(p.longflag))
                << value;
      }
    }
    job->returnFile = job->folder->path() + "/return-parameters.txt";
    job->arguments = flagged;
    job->arguments << "--returnparameterfile" << job->returnFile;
    for (const auto& [index, value] : positional)
    {
      job->arguments << value;
    }
    return job;
  }

private:
  QString name_;
  QString program_;
  cli::CliModule cli_;
};

} // namespace

std::vector<std::unique_ptr<Module>>
discoverCliModules(const QString& folder, const QStringList& taken, QStringList& problems)
{
  std::vector<std::unique_ptr<Module>> modules;
  QDir dir(folder);
  if (folder.isEmpty() || !dir.exists())
  {
    return modules;
  }
  for (const QFileInfo& file : dir.entryInfoList(QDir::Files | QDir::Executable, QDir::Name))
  {
    if (file.fileName().contains('.'))
    {
      continue; // Slicer's rule on Linux: a CLI executable has no dot in its name
    }
    QByteArray xml;
    QFile sibling(file.absolutePath() + "/" + file.fileName() + ".xml");
    if (sibling.open(QIODevice::ReadOnly))
    {
      xml = sibling.readAll();
    }
    else
    {
      QProcess process;
      process.start(file.absoluteFilePath(), {"--xml"});
      if (!process.waitForFinished(5000) || process.exitCode() != 0)
      {
        process.kill();
        problems << QObject::tr("%1: no XML description (no .xml beside it, --xml failed)")
                        .arg(file.fileName());
        continue;
      }
      xml = process.readAllStandardOutput();
    }
    try
    {
      QString name = file.fileName();
      if (taken.contains(name))
      {
        name += " (CLI)";
      }
      modules.push_back(
          std::make_unique<CliAdapter>(name, file.absoluteFilePath(), xml.toStdString()));
    }
    catch (const std::exception& e)
    {
      problems << QObject::tr("%1: its XML description does not parse: %2")
                      .arg(file.fileName(), QString::fromUtf8(e.what()));
    }
  }
  return modules;
}

} // namespace tubular::workbench
