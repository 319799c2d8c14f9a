#include "CLI/CommandProgress.h"

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkNew.h>
#include <vtkObject.h>

#include <algorithm>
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

void CommandProgress::report(double fraction, const std::string& stage)
{
  fraction_ = std::max(fraction_, fraction);
  if (stage != lastStage_)
  {
    const double now = secondsNow();
    if (!lastStage_.empty())
    {
      const auto found = std::find_if(times_.begin(), times_.end(),
                                      [&](const auto& entry) { return entry.first == lastStage_; });
      if (found == times_.end())
      {
        times_.emplace_back(lastStage_, now - stageStart_);
      }
      else
      {
        found->second += now - stageStart_;
      }
    }
    stageStart_ = now;
    lastStage_ = stage;
    if (!slicer_ && !stage.empty())
    {
      err_ << "[" << std::setw(3) << static_cast<int>(std::round(100.0 * fraction_)) << "%] "
           << stage << std::endl;
    }
  }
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
