#include "vtkPlateDesignLogic.h"

#include "Core/Cancel.h"

#include "Core/Errors.h"
#include "PlateDesignRun.h"
#include "Rendering/DisplayCheck.h"
#include "Scene/ParameterValues.h"
#include "Scene/vtkTubularParameterNode.h"
#include "Scene/vtkTubularPlateSetNode.h"

#include <vtkCommand.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>

#include <cmath>
#include <sstream>

vtkStandardNewMacro(vtkPlateDesignLogic);

namespace
{

using L = vtkPlateDesignLogic;

std::string textOf(vtkTubularParameterNode* p, const char* name)
{
  const char* text = p ? p->GetParameter(name) : nullptr;
  return text ? text : "";
}

} // namespace

void vtkPlateDesignLogic::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "NumberOfSubjects: " << this->NumberOfSubjects << "\n";
}

const char* vtkPlateDesignLogic::GetParameterNames()
{
  return "RegionBox,RegionMask,RegionCurve,Plates,MaxPlates,Restarts,Seed,Thickness,Gap,Pictures";
}

void vtkPlateDesignLogic::SetDefaultParameters(vtkTubularParameterNode* parameters)
{
  if (!parameters)
  {
    return;
  }
  const std::pair<const char*, const char*> defaults[] = {
      {RegionBoxParameter, ""},   {RegionMaskParameter, ""},  {RegionCurveParameter, ""},
      {PlatesParameter, "4"},     {MaxPlatesParameter, "20"}, {RestartsParameter, "10"},
      {SeedParameter, "1"},       {ThicknessParameter, "2"},  {GapParameter, "0"},
      {PicturesParameter, "true"}};
  for (const auto& [name, value] : defaults)
  {
    if (!parameters->HasParameter(name))
    {
      parameters->SetParameter(name, value);
    }
  }
}

bool vtkPlateDesignLogic::DesignPlates(const char* modelFolder, vtkTubularParameterNode* parameters,
                                       const char* outputFolder, vtkTubularPlateSetNode* plates)
{
  this->ErrorMessage.clear();
  this->Report.clear();
  const tubular::ClearOnExit clearCancel(this->CancelRequested);
  try
  {
    if (!modelFolder || !*modelFolder || !outputFolder || !*outputFolder)
    {
      throw tubular::InvalidInputError("PlateDesign needs a model folder and an output folder");
    }
    tubular::platedesign::DesignSettings s;
    const std::string box = textOf(parameters, RegionBoxParameter);
    if (!box.empty())
    {
      const std::vector<double> v = tubular::parseNumbers(box.c_str(), "regionBox", 4);
      s.region.box = std::array<double, 4>{v[0], v[1], v[2], v[3]};
    }
    s.region.mask = textOf(parameters, RegionMaskParameter);
    s.region.curvePath = textOf(parameters, RegionCurveParameter);
    s.plates = tubular::parameterInteger(parameters, PlatesParameter, 4, 1, 1000);
    s.maxPlates = tubular::parameterInteger(parameters, MaxPlatesParameter, 20, 1, 1000);
    s.restarts = tubular::parameterInteger(parameters, RestartsParameter, 10, 0, 10000);
    s.seed = static_cast<std::uint64_t>(
        tubular::parameterInteger(parameters, SeedParameter, 1, 0, 2147483647));
    s.thickness = tubular::parameterNumber(parameters, ThicknessParameter, 2.0, 1e-3, 100.0);
    s.gap = tubular::parameterNumber(parameters, GapParameter, 0.0, 0.0, 100.0);
    const std::string pictures = textOf(parameters, PicturesParameter);
    s.pictures = pictures.empty() || tubular::parseBoolean(pictures.c_str());
    s.progress = [this](double fraction, const std::string& stage)
    {
      this->Progress = fraction;
      this->ProgressText = stage;
      this->InvokeEvent(vtkCommand::ProgressEvent, &fraction);
    };
    s.keepGoing = [this]() { return !this->CancelRequested.load(); };
    const tubular::platedesign::DesignResult result = tubular::platedesign::designPlates(
        modelFolder, s, outputFolder, tubular::currentCommandLine());
    const auto& chosen = result.clusterings[result.chosen];
    this->NumberOfSubjects = static_cast<int>(result.ids.size());
    this->NumberOfRegionLandmarks = static_cast<int>(result.region.size());
    this->E50 = chosen.e50;
    this->E90 = chosen.e90;
    this->E100 = chosen.e100;
    this->Report = result.report;
    if (plates)
    {
      plates->SetAndObservePolyData(result.plateSet);
      plates->SetAttribute("PlateDesign.OutputFolder", outputFolder);
      plates->SetAttribute("PlateDesign.Plates", std::to_string(chosen.plates).c_str());
      if (!plates->GetName() || !*plates->GetName())
      {
        plates->SetName("Plates");
      }
    }
    return true;
  }
  catch (const tubular::CancelledError&)
  {
    this->ErrorMessage = "PlateDesign: the run was cancelled; nothing was written";
  }
  catch (const tubular::Error& error)
  {
    this->ErrorMessage = error.what();
  }
  catch (const std::bad_alloc&)
  {
    this->ErrorMessage = "PlateDesign: not enough memory for this region and population";
  }
  catch (const std::exception& error) // the file system
  {
    this->ErrorMessage = std::string("PlateDesign: ") + error.what();
  }
  return false;
}
