#include "CLI/CommandProgress.h"

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkNew.h>
#include <vtkObject.h>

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

void CommandProgress::report(double fraction, const std::string& stage)
{
  if (slicer_)
  {
    slicer_->report(fraction, stage);
  }
  else if (stage != lastStage_)
  {
    lastStage_ = stage;
    err_ << "[" << std::setw(3) << static_cast<int>(std::round(100.0 * fraction)) << "%] " << stage
         << std::endl;
  }
}

void CommandProgress::finish()
{
  if (slicer_)
  {
    slicer_->finish();
  }
}

} // namespace tubular::cli
