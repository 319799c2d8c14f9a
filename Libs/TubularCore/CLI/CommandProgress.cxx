#include "CLI/CommandProgress.h"

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkNew.h>
#include <vtkObject.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <ostream>

namespace tubular::cli
{

CommandProgress::CommandProgress(OutputStyle style, std::ostream& out, std::ostream& err,
                                 const std::string& name, const std::string& comment)
    : style_(style), err_(err)
{
  if (style == OutputStyle::Slicer)
  {
    slicer_ = std::make_unique<SlicerProgress>(out, name, comment);
  }
}

CommandProgress::~CommandProgress()
{
  finish();
}

void CommandProgress::observe(vtkObject* logic, std::function<std::string()> stage)
{
  stage_ = std::move(stage);
  vtkNew<vtkCallbackCommand> callback;
  callback->SetClientData(this);
  callback->SetCallback(
      [](vtkObject*, unsigned long, void* client, void* data)
      {
        auto* self = static_cast<CommandProgress*>(client);
        self->report(*static_cast<double*>(data), self->stage_ ? self->stage_() : std::string());
      });
  logic->AddObserver(vtkCommand::ProgressEvent, callback);
}

namespace
{

double secondsNow()
{
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

} // namespace

// Stages that differ only in their counts ("embedding level of 70 vertices") are one stage for
// the times and the shell's progress lines: a number standing as a word becomes '#' (numbers
// inside names, such as file names, stay); what follows ": " is a detail of the stage
// ("preparing subjects: knee-03 (3 of 25)").
std::string stageKey(const std::string& text)
{
  const std::string stage = text.substr(0, text.find(": "));
  std::string key;
  for (size_t i = 0; i < stage.size(); ++i)
  {
    const bool startsWord = i == 0 || stage[i - 1] == ' ';
    if (startsWord && std::isdigit(static_cast<unsigned char>(stage[i])))
    {
      size_t end = i;
      while (end < stage.size() &&
             (std::isdigit(static_cast<unsigned char>(stage[end])) || stage[end] == '.'))
      {
        ++end;
      }
      if (end == stage.size() || stage[end] == ' ' || stage[end] == ',' || stage[end] == ')')
      {
        key += '#';
        i = end - 1;
        continue;
      }
    }
    key += stage[i];
  }
  return key;
}

void CommandProgress::report(double fraction, const std::string& text)
{
  fraction_ = std::max(fraction_, fraction);
  // A logic's own "done" ends its part; the command goes on (writing), so it starts no stage.
  const std::string stage = text == "done" ? lastStage_ : text;
  const std::string key = stageKey(stage);
  if (key != lastKey_)
  {
    const double now = secondsNow();
    if (!lastKey_.empty())
    {
      const auto found = std::find_if(times_.begin(), times_.end(),
                                      [&](const auto& entry) { return entry.first == lastKey_; });
      if (found == times_.end())
      {
        times_.emplace_back(lastKey_, now - stageStart_);
      }
      else
      {
        found->second += now - stageStart_;
      }
    }
    stageStart_ = now;
    lastKey_ = key;
  }
  // At a shell: a line per stage, and within a long stage one per tenth of the work.
  if (!slicer_ && !stage.empty() && stage != lastStage_ &&
      (key != lastPrintedKey_ || fraction_ >= lastPrinted_ + 0.1))
  {
    err_ << "[" << std::setw(3) << static_cast<int>(std::round(100.0 * fraction_)) << "%] " << stage
         << std::endl;
    lastPrintedKey_ = key;
    lastPrinted_ = fraction_;
  }
  lastStage_ = stage;
  if (slicer_)
  {
    slicer_->report(fraction_, stage);
  }
}

void CommandProgress::finish()
{
  report(fraction_, "");
  if (slicer_)
  {
    slicer_->finish();
  }
}

std::vector<std::pair<std::string, double>> CommandProgress::stageTimes() const
{
  return times_;
}

} // namespace tubular::cli
