#pragma once

// What every command of the suite does the same way: the command line checked against the
// module's XML, its file names checked against each other before any work, a display when it
// renders, progress and per-stage times, inputs read into scene nodes, outputs written together
// at the end (none on failure or interruption), return parameters, errors and exit codes.
// A module's command is its XML plus the code that fills the parameter node, runs the logic on
// nodes and names what to write (see CommandDefinition).

#include "CLI/CliModule.h"
#include "CLI/CommandProgress.h"

#include <vtkSmartPointer.h>

#include <functional>
#include <iosfwd>
#include <memory>
#include <string>
#include <utility>
#include <vector>

class vtkObject;
class vtkTubularMarkupsNode;
class vtkTubularModelNode;
class vtkTubularNode;
class vtkTubularParameterNode;
class vtkTubularScene;
class vtkTubularVolumeNode;

namespace tubular
{
class OutputFileSet;
}

namespace tubular::cli
{

/// One run of a command: what the module's code works with.
class CommandRun
{
public:
  /// `name` and `comment` start the progress ("CylParam", "Parameterizing colon.vtk");
  /// `parameters` is the module's filled parameter node (a new one when null).
  CommandRun(const CliModule& cli, const std::string& program, OutputStyle style, std::ostream& out,
             std::ostream& err, const std::string& name, const std::string& comment,
             vtkTubularParameterNode* parameters = nullptr);
  ~CommandRun();
  CommandRun(const CommandRun&) = delete;
  CommandRun& operator=(const CommandRun&) = delete;

  const CliModule& cli() const { return cli_; }
  const std::string& program() const { return program_; }
  OutputStyle style() const { return style_; }
  vtkTubularScene* scene() const;
  vtkTubularParameterNode* parameters() const;

  /// Shows the progress events of `logic`; `stage` names the current stage when asked.
  void observe(vtkObject* logic, std::function<std::string()> stage);
  /// Starts a stage of the command's own (reading, writing), for progress and times.
  void stage(const std::string& name);

  /// Reads the file of the XML parameter `name` into a new node of the scene. Throw Error
  /// naming the input and the problem.
  vtkTubularModelNode* readModel(const std::string& name);
  vtkTubularVolumeNode* readVolume(const std::string& name, bool labelMap = false);

  /// Writes a node's data (a model, volume, markups or table) to the file of the XML output
  /// parameter `name`, or to `path`; nothing reaches its final name before the run succeeded.
  void write(vtkTubularNode* node, const std::string& name);
  void writeTo(vtkTubularNode* node, const std::string& path);
  /// The name to write an output `path` under until the run succeeded (for renderers).
  std::string stagedPath(const std::string& path);

  /// `message` naming the outputs by their final names rather than the temporary ones.
  std::string withFinalNames(const std::string& message) const;

  /// A result for --returnparameterfile (and the report of a shell run).
  void result(const std::string& name, const std::string& value);
  /// Text for the report of a shell run.
  void report(const std::string& text);
  /// Something the user should know although the run succeeds: "<program>: warning: <text>" on
  /// the error stream at once (where Slicer shows a CLI's warnings).
  void warn(const std::string& text);

  /// Commits the outputs and the return parameters (used by runCommand).
  void finish();
  const std::vector<std::pair<std::string, std::string>>& results() const { return results_; }
  const std::string& reportText() const { return report_; }
  /// "reading 0.21 s, checking the tube 0.05 s, ...".
  std::string stageTimes() const;
  /// The exit code of a run that succeeded (0; a command may report partial success, e.g. 1
  /// when some inputs were skipped).
  void setExitCode(int code) { exitCode_ = code; }
  int exitCode() const { return exitCode_; }

private:
  const CliModule& cli_;
  std::string program_;
  OutputStyle style_;
  std::ostream& err_;
  std::unique_ptr<CommandProgress> progress_;
  vtkSmartPointer<vtkTubularScene> scene_;
  vtkSmartPointer<vtkTubularParameterNode> parameters_;
  std::unique_ptr<OutputFileSet> outputs_;
  std::vector<std::pair<std::string, std::string>> results_;
  std::string report_;
  int exitCode_ = 0;
};

/// What a module's command supplies.
struct CommandDefinition
{
  /// The module's name, which starts its messages ("CylParam").
  std::string name;
  /// Its Slicer CLI description.
  std::string xml;
  /// "Parameterizing <input>": the progress comment; the input parameter's name is used.
  std::string action;
  std::string mainInput;
  /// Copies the command line onto the parameter node; returns an error phrase for what the
  /// XML cannot express ("" when fine). May be empty.
  std::function<std::string(const CliModule&, vtkTubularParameterNode*)> fillParameters;
  /// Files the command writes besides its XML output parameters (derived names). May be empty.
  std::function<std::vector<std::string>(const CliModule&)> extraOutputs;
  /// Whether the command line asks for pictures, which need a display. May be empty (never).
  std::function<bool(const CliModule&)> renders;
  /// The work: reads the inputs, runs the logic, writes the outputs and results through `run`.
  /// Returns "" on success, else the message for the user (naming the input); may throw
  /// tubular::Error.
  std::function<std::string(CommandRun& run)> execute;
  /// The exit code when `execute` fails (1; a command whose partial success is 1 uses 2).
  int failureExitCode = 1;
};

/// Runs a command: returns the process exit code (0 done, or the run's own code; 1, or the
/// command's failureExitCode, refused or failed; 2 bad command line). Messages go to `err`, the
/// report (shell style) or Slicer's progress protocol to `out`. On any failure no output file is
/// left at its name, nor is any input changed.
int runCommand(const CommandDefinition& command, int argc, const char* const* argv,
               OutputStyle style, std::ostream& out, std::ostream& err);

/// The file names of a command line that do not go together, as an error phrase ("" when
/// fine): an output that is an input (the same file under any name), two outputs that are one
/// file, an output in a folder that does not exist or that is a folder, an output with an
/// extension its parameter does not take.
std::string checkFileNames(const CliModule& cli, const std::vector<std::string>& extraOutputs);

} // namespace tubular::cli
