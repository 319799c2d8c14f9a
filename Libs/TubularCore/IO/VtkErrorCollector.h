#pragma once

// Turning the errors a VTK object reports into exceptions. Internal to IO/.

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkNew.h>
#include <vtkObject.h>

#include <cctype>
#include <string>

namespace tubular::detail
{

// Collects the error messages a VTK algorithm reports instead of letting them go to stderr.
class VtkErrorCollector
{
public:
  explicit VtkErrorCollector(vtkObject* algorithm)
  {
    callback_->SetClientData(this);
    callback_->SetCallback(
        [](vtkObject*, unsigned long, void* client, void* data)
        {
          auto* self = static_cast<VtkErrorCollector*>(client);
          if (self->message_.empty() && data)
          {
            self->message_ = static_cast<const char*>(data);
          }
          self->failed_ = true;
        });
    algorithm->AddObserver(vtkCommand::ErrorEvent, callback_);
    algorithm->AddObserver(vtkCommand::WarningEvent, callback_);
  }
  bool failed() const { return failed_; }
  std::string message() const
  {
    // VTK messages start with a source location and the object ("vtkXMLDataParser (0x..): ");
    // keep what follows.
    std::string text = message_;
    while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back())))
    {
      text.pop_back();
    }
    const auto object = text.find("): ");
    if (object != std::string::npos)
    {
      return text.substr(object + 3);
    }
    const auto colon = text.rfind(": ");
    return colon == std::string::npos ? text : text.substr(colon + 2);
  }

private:
  vtkNew<vtkCallbackCommand> callback_;
  std::string message_;
  bool failed_ = false;
};

} // namespace tubular::detail
