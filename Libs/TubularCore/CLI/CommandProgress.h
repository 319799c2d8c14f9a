#pragma once

#include "CLI/CliModule.h"

#include <functional>
#include <iosfwd>
#include <memory>
#include <string>
#include <utility>
#include <vector>

class vtkObject;

namespace tubular::cli
{

/// How a command talks to its caller.
enum class OutputStyle
{
  /// Slicer's CLI protocol on stdout (<filter-progress> tags), messages on stderr.
  Slicer,
  /// A progress line per stage on stderr and the report on stdout, for people at a shell.
  Shell,
};

/// Forwards the progress of a logic (vtkCommand::ProgressEvent with a double* fraction) to the
/// command's output in its style. `stage` names the current stage when asked.
class CommandProgress
{
public:
  CommandProgress(OutputStyle style, std::ostream& out, std::ostream& err, const std::string& name,
                  const std::string& comment);
  ~CommandProgress();
  CommandProgress(const CommandProgress&) = delete;
  CommandProgress& operator=(const CommandProgress&) = delete;

  /// Starts listening to `logic`; `stage` is read at every event.
  void observe(vtkObject* logic, std::function<std::string()> stage);
  void report(double fraction, const std::string& stage);
  void finish();

  /// The last fraction reported.
  double fraction() const { return fraction_; }
  /// Each stage with the seconds it took, in order (a stage seen again adds to its time;
  /// stages that differ only in their numbers are one, named with '#' for the numbers).
  std::vector<std::pair<std::string, double>> stageTimes() const;

private:
  OutputStyle style_;
  std::ostream& err_;
  std::unique_ptr<SlicerProgress> slicer_;
  std::function<std::string()> stage_;
  std::string lastStage_;
  std::string lastKey_;        // the stage without its numbers
  std::string lastPrintedKey_; // of the last line printed at a shell
  double lastPrinted_ = -1.0;
  double fraction_ = 0.0;
  double stageStart_ = 0.0;
  std::vector<std::pair<std::string, double>> times_;
};

} // namespace tubular::cli
