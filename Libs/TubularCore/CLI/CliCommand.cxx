#include "CLI/CliCommand.h"

#include "Core/Errors.h"
#include "IO/AtomicFile.h"
#include "IO/FileProblem.h"
#include "IO/ImageIO.h"
#include "IO/MeshIO.h"
#include "IO/OutputFolder.h"
#include "Rendering/DisplayCheck.h"
#include "Scene/SceneStorage.h"
#include "Scene/vtkTubularModelNode.h"
#include "Scene/vtkTubularParameterNode.h"
#include "Scene/vtkTubularScene.h"
#include "Scene/vtkTubularVolumeNode.h"

#include <vtkNew.h>
#include <vtkPolyData.h>

#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <new>
#include <ostream>
#include <sstream>

namespace tubular::cli
{

namespace fs = std::filesystem;

namespace
{

bool endsWith(const std::string& text, const std::string& suffix)
{
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string lower(std::string text)
{
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

// The extensions an output parameter takes: its fileExtensions, else those of its kind.
std::vector<std::string> acceptedExtensions(const CliParameter& p)
{
  if (!p.fileExtensions.empty())
  {
    return p.fileExtensions;
  }
  if (p.tag == "geometry")
  {
    return surfaceFileExtensions();
  }
  if (p.tag == "image")
  {
    return {".nrrd", ".nii.gz", ".nii", ".mha"};
  }
  if (p.tag == "pointfile")
  {
    return {".mrk.json"};
  }
  if (p.tag == "table")
  {
    return {".csv", ".tsv"};
  }
  return {};
}

std::string joined(const std::vector<std::string>& items)
{
  std::string text;
  for (const auto& item : items)
  {
    text += (text.empty() ? "" : " ") + item;
  }
  return text;
}

struct NamedPath
{
  std::string role; // "input 'x'" / "output 'y'" for messages
  std::string path;
  bool folder = false; // a <directory> parameter
};

std::string checkOutputLocation(const NamedPath& output)
{
  std::error_code error;
  if (fs::is_directory(output.path, error))
  {
    return output.role + " is a folder; give a file name";
  }
  const fs::path parent = fs::absolute(output.path, error).parent_path();
  if (!fs::is_directory(parent, error))
  {
    return output.role + ": the folder '" + parent.string() + "' does not exist";
  }
  return "";
}

} // namespace

std::string checkFileNames(const CliModule& cli, const std::vector<std::string>& extraOutputs)
{
  std::vector<NamedPath> inputs, outputs, outputFolders;
  for (const CliParameter& p : cli.parameters())
  {
    if (!p.isPath() || p.channel.empty() || !cli.has(p.name))
    {
      continue;
    }
    const std::string path = cli.text(p.name);
    if (p.channel == "input")
    {
      std::error_code error;
      if (!fs::exists(path, error) && p.tag == "directory")
      {
        // A folder that a killed run had moved aside (between its two renames) comes back.
        removeDeadRunsDebris(path);
      }
      // A folder may be an input where a file is asked for (a DICOM series): its reader says.
      const std::string problem = fileProblem(path, PathKind::FileOrFolder);
      if (!problem.empty())
      {
        return "input '" + path + "': " + problem;
      }
      inputs.push_back({(p.tag == "directory" ? "input folder '" : "input file '") + path + "'",
                        path, p.tag == "directory"});
      continue;
    }
    const NamedPath output{"output '" + path + "' (" + p.name + ")", path};
    if (p.tag == "directory")
    {
      outputFolders.push_back({output.role, path, true});
      // An output folder may exist (the command decides whether it may write into it); its
      // parent must.
      std::error_code error;
      if (fs::exists(path, error) && !fs::is_directory(path, error))
      {
        return output.role + " is a file; give a folder";
      }
      const fs::path parent = fs::absolute(fs::path(path).lexically_normal(), error).parent_path();
      if (!fs::exists(path, error) && !fs::is_directory(parent, error))
      {
        return output.role + ": the folder '" + parent.string() + "' does not exist";
      }
      for (const NamedPath& input : inputs)
      {
        if (namesSameFile(path, input.path))
        {
          return output.role + " is the " + input.role + "; choose another folder";
        }
      }
      continue;
    }
    const auto extensions = acceptedExtensions(p);
    if (!extensions.empty() &&
        std::none_of(extensions.begin(), extensions.end(),
                     [&](const std::string& e) { return endsWith(lower(path), lower(e)); }))
    {
      return output.role + ": unknown " + (p.tag == "geometry" ? "surface " : "") +
             "file extension (use " + joined(extensions) + ")";
    }
    outputs.push_back(output);
  }
  for (const std::string& path : extraOutputs)
  {
    outputs.push_back({"output '" + path + "'", path});
  }
  if (!cli.returnParameterFile().empty())
  {
    outputs.push_back({"the return parameter file '" + cli.returnParameterFile() + "'",
                       cli.returnParameterFile()});
  }
  for (size_t i = 0; i < outputs.size(); ++i)
  {
    const std::string location = checkOutputLocation(outputs[i]);
    if (!location.empty())
    {
      return location;
    }
    for (const NamedPath& input : inputs)
    {
      if (namesSameFile(outputs[i].path, input.path))
      {
        return outputs[i].role + " is the " + input.role + "; choose another name";
      }
      if (input.folder && isInsideFolder(outputs[i].path, input.path))
      {
        return outputs[i].role + " lies in the " + input.role +
               " (writing it would change an input); choose a place outside it";
      }
    }
    for (const NamedPath& folder : outputFolders)
    {
      if (isInsideFolder(outputs[i].path, folder.path))
      {
        return outputs[i].role + " lies in the " + folder.role +
               ", which the run replaces whole; choose a place outside it";
      }
    }
    for (size_t k = 0; k < i; ++k)
    {
      if (namesSameFile(outputs[i].path, outputs[k].path))
      {
        return outputs[i].role + " and " + outputs[k].role +
               " are the same file; give each its own name";
      }
    }
  }
  return "";
}

CommandRun::CommandRun(const CliModule& cli, const std::string& program, OutputStyle style,
                       std::ostream& out, std::ostream& err, const std::string& name,
                       const std::string& comment, vtkTubularParameterNode* parameters)
    : cli_(cli), program_(program), style_(style), err_(err),
      progress_(std::make_unique<CommandProgress>(style, out, err, name, comment)),
      scene_(vtkSmartPointer<vtkTubularScene>::New()),
      parameters_(parameters ? vtkSmartPointer<vtkTubularParameterNode>(parameters)
                             : vtkSmartPointer<vtkTubularParameterNode>::New()),
      outputs_(std::make_unique<OutputFileSet>())
{
  scene_->AddNode(parameters_);
}

CommandRun::~CommandRun() = default;

vtkTubularScene* CommandRun::scene() const
{
  return scene_;
}

vtkTubularParameterNode* CommandRun::parameters() const
{
  return parameters_;
}

void CommandRun::observe(vtkObject* logic, std::function<std::string()> stage)
{
  progress_->observe(logic, std::move(stage));
}

void CommandRun::stage(const std::string& name)
{
  progress_->report(progress_->fraction(), name);
}

vtkTubularModelNode* CommandRun::readModel(const std::string& name)
{
  const std::string path = cli_.text(name);
  stage("reading " + path);
  vtkNew<vtkTubularModelNode> node;
  node->SetAndObservePolyData(readSurface(path));
  node->SetName(path.c_str());
  scene_->AddNode(node);
  return node;
}

vtkTubularVolumeNode* CommandRun::readVolume(const std::string& name, bool labelMap)
{
  const std::string path = cli_.text(name);
  stage("reading " + path);
  vtkTubularVolumeNode* node = scene_->AddVolumeFromFile(path.c_str(), labelMap);
  if (!node)
  {
    throw InvalidInputError(std::string("input ") + scene_->GetErrorMessage());
  }
  node->SetName(path.c_str());
  return node;
}

std::string CommandRun::stagedPath(const std::string& path)
{
  return outputs_->stage(path);
}

void CommandRun::write(vtkTubularNode* node, const std::string& name)
{
  writeTo(node, cli_.text(name));
}

void CommandRun::writeTo(vtkTubularNode* node, const std::string& path)
{
  stage("writing " + path);
  try
  {
    writeNodeData(node, outputs_->stage(path));
  }
  catch (const Error& error)
  {
    throw InvalidInputError(std::string("output ") + error.what());
  }
}

std::string CommandRun::withFinalNames(const std::string& message) const
{
  return outputs_->withFinalNames(message);
}

void CommandRun::result(const std::string& name, const std::string& value)
{
  results_.emplace_back(name, value);
}

void CommandRun::report(const std::string& text)
{
  report_ += text;
}

void CommandRun::warn(const std::string& text)
{
  err_ << program_ << ": warning: " << text << std::endl;
}

void CommandRun::finish()
{
  if (!cli_.returnParameterFile().empty())
  {
    CliModule::writeReturnParameters(results_, outputs_->stage(cli_.returnParameterFile()));
  }
  progress_->report(1.0, "");
  outputs_->commit();
  progress_->finish();
}

std::string CommandRun::stageTimes() const
{
  std::ostringstream out;
  out << std::fixed << std::setprecision(2);
  double total = 0.0;
  for (const auto& [stage, seconds] : progress_->stageTimes())
  {
    out << (total > 0.0 || out.tellp() > 0 ? ", " : "") << stage << " " << seconds << " s";
    total += seconds;
  }
  out << "; total " << total << " s";
  return out.str();
}

int runCommand(const CommandDefinition& command, int argc, const char* const* argv,
               OutputStyle style, std::ostream& out, std::ostream& err)
{
  const std::string program = argc > 0 ? argv[0] : command.name;
  CliModule cli(command.xml);
  int exitCode = 0;
  if (!cli.parse(argc, argv, out, err, exitCode))
  {
    return exitCode;
  }
  const auto refuse = [&](const std::string& message, int code)
  {
    err << program << ": " << message << std::endl;
    return code;
  };
  // What the command line says, then the files it names, then the display: all before any
  // work.
  vtkNew<vtkTubularParameterNode> parameters;
  if (command.fillParameters)
  {
    std::string problem;
    try
    {
      problem = command.fillParameters(cli, parameters);
    }
    catch (const Error& error)
    {
      problem = error.what();
    }
    if (!problem.empty())
    {
      return refuse(problem, 2);
    }
  }
  const std::vector<std::string> extras =
      command.extraOutputs ? command.extraOutputs(cli) : std::vector<std::string>();
  const std::string names = checkFileNames(cli, extras);
  if (!names.empty())
  {
    return refuse(names, 2);
  }
  if (command.renders && command.renders(cli))
  {
    const std::string reason = renderingUnavailableReason();
    if (!reason.empty())
    {
      return refuse(renderingHint(reason, currentCommandLine()), 1);
    }
  }
  removePartialFilesOnInterrupt(program);
  const std::string input = command.mainInput.empty() ? "" : cli.text(command.mainInput);
  CommandRun run(cli, program, style, out, err, command.name, command.action + " " + input,
                 parameters);
  std::string failure;
  try
  {
    failure = command.execute(run);
    if (failure.empty())
    {
      run.finish();
    }
  }
  catch (const Error& error)
  {
    failure = command.name + ": " + error.what();
  }
  catch (const std::bad_alloc&)
  {
    failure = command.name + ": there is not enough memory for " +
              (input.empty() ? std::string("this run") : "'" + input + "'");
  }
  catch (const std::exception& error)
  {
    failure = command.name + ": unexpected failure: " + error.what();
  }
  if (!failure.empty())
  {
    err << run.withFinalNames(failure) << std::endl;
    return command.failureExitCode;
  }
  if (style == OutputStyle::Shell)
  {
    out << run.reportText();
    for (const auto& [name, value] : run.results())
    {
      out << name << " = " << value << "\n";
    }
  }
  out << "Times: " << run.stageTimes() << std::endl;
  return run.exitCode();
}

} // namespace tubular::cli
