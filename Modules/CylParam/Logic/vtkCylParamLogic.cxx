#include "vtkCylParamLogic.h"

#include "Core/Cancel.h"
#include "Core/Errors.h"
#include "IO/MeshConversion.h"
#include "Parameterization/TubeParameterization.h"
#include "Rendering/ParameterizationDisplay.h"
#include "Scene/ArrayNames.h"
#include "Scene/ParameterValues.h"
#include "Scene/ParameterizedModel.h"
#include "Scene/vtkTubularModelNode.h"
#include "Scene/vtkTubularParameterNode.h"
#include "Segmentation/SurfaceRepair.h"

#include <vtkCellData.h>
#include <vtkCommand.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIdTypeArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>

#include <algorithm>
#include <climits>
#include <cstdlib>
#include <sstream>

vtkStandardNewMacro(vtkCylParamLogic);

namespace
{

using tubular::parseBoolean;
using tubular::parseNumbers;

std::vector<tubular::ParameterPin> parsePins(const char* text)
{
  std::vector<tubular::ParameterPin> pins;
  if (!text || !*text)
  {
    return pins;
  }
  std::stringstream in(text);
  std::string entry;
  while (std::getline(in, entry, ';'))
  {
    if (entry.find_first_not_of(" \t") == std::string::npos)
    {
      continue;
    }
    const std::vector<double> values = parseNumbers(entry.c_str(), "Pins (vertex,angle,axial)", 3);
    pins.push_back({static_cast<int>(values[0]), values[1], values[2]});
  }
  return pins;
}

tubular::TubeParameterizationOptions optionsFrom(vtkTubularParameterNode* parameters)
{
  tubular::TubeParameterizationOptions options;
  const auto get = [parameters](const char* name) -> const char*
  { return parameters ? parameters->GetParameter(name) : nullptr; };
  const char* method = get(vtkCylParamLogic::MethodParameter);
  options.method =
      tubular::methodFromName(method && *method ? method : vtkCylParamLogic::DefaultMethod);
  options.preparation.openClosedSurface = parseBoolean(get(vtkCylParamLogic::OpenEndsParameter));
  const auto radius =
      parseNumbers(get(vtkCylParamLogic::OpeningRadiusParameter), "OpeningRadius", 1);
  if (!radius.empty())
  {
    options.preparation.opening.radius = radius[0];
  }
  const auto points =
      parseNumbers(get(vtkCylParamLogic::OpeningPointsParameter), "OpeningPoints", 6);
  if (!points.empty())
  {
    options.preparation.opening.centres = {{Eigen::Vector3d(points[0], points[1], points[2]),
                                            Eigen::Vector3d(points[3], points[4], points[5])}};
  }
  const auto first =
      parseNumbers(get(vtkCylParamLogic::FirstEndPointParameter), "FirstEndPoint", 3);
  if (!first.empty())
  {
    options.preparation.firstEndPoint = Eigen::Vector3d(first[0], first[1], first[2]);
  }
  options.pins = parsePins(get(vtkCylParamLogic::PinsParameter));
  options.allowFlippedTriangles =
      parseBoolean(get(vtkCylParamLogic::AllowFlippedTrianglesParameter));
  const auto seam =
      parseNumbers(get(vtkCylParamLogic::SeamStartVertexParameter), "SeamStartVertex", 1);
  if (!seam.empty())
  {
    options.seamStartVertex = static_cast<int>(seam[0]);
  }
  return options;
}

std::string describe(const tubular::TubeParameterization& result)
{
  std::ostringstream out;
  const auto& tube = result.tube;
  const auto& d = result.distortion;
  out << "Surface: " << tube.mesh.vertexCount() << " vertices, " << tube.mesh.faceCount()
      << " triangles; ends of " << tube.ends.first.size() << " and " << tube.ends.second.size()
      << " edges\n";
  if (tube.mergedVertexCount > 0)
  {
    out << "Coincident vertices merged: " << tube.mergedVertexCount << " (" << tube.droppedFaceCount
        << " zero-area triangles dropped)\n";
  }
  if (tube.opened && tube.opening)
  {
    out << "Opened at both ends with a radius of " << tube.opening->radius << " mm\n";
  }
  out << "Triangles reoriented: " << tube.reorientedFaceCount
      << ", boundary ears flipped: " << tube.flippedEarCount;
  if (tube.trimmedEarCount > 0)
  {
    out << ", cut off: " << tube.trimmedEarCount;
  }
  if (tube.trimmedFanCount > 0)
  {
    out << ", boundary fans cut off: " << tube.trimmedFanCount;
  }
  if (!tube.remainingEars.empty())
  {
    out << " (" << tube.remainingEars.size() << " could not be removed)";
  }
  out << "\n";
  out << "Method: " << result.map.method << ", cylinder length h = " << result.map.length << "\n";
  out << "Distortion (1 = none): Dirichlet " << d.totalDirichlet << ", stretch " << d.totalStretch
      << ", area " << d.totalArea << ", angle " << d.totalAngle << "\n";
  out << "Flipped triangles: " << d.flippedFaces.size();
  for (size_t i = 0; i < d.flippedFaces.size() && i < 10; ++i)
  {
    out << (i ? ", " : " (ids ") << d.flippedFaces[i];
  }
  if (!d.flippedFaces.empty())
  {
    out << (d.flippedFaces.size() > 10 ? ", ...)" : ")");
  }
  out << ", degenerate in the map: " << d.degenerateFaces.size() << "\n";
  return out.str();
}

} // namespace

const char* vtkCylParamLogic::GetParameterNames()
{
  static const std::string names = []
  {
    std::string joined;
    for (const char* name :
         {MethodParameter, OpenEndsParameter, OpeningRadiusParameter, OpeningPointsParameter,
          FirstEndPointParameter, PinsParameter, SeamStartVertexParameter,
          AllowFlippedTrianglesParameter, RepairParameter, RepairVoxelSizeParameter})
    {
      joined += (joined.empty() ? "" : ",") + std::string(name);
    }
    return joined;
  }();
  return names.c_str();
}

void vtkCylParamLogic::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "CylinderLength: " << this->CylinderLength << "\n";
  os << indent << "ErrorMessage: " << this->ErrorMessage << "\n";
}

void vtkCylParamLogic::SetDefaultParameters(vtkTubularParameterNode* parameters)
{
  if (!parameters)
  {
    return;
  }
  parameters->SetModuleName("CylParam");
  const std::pair<const char*, const char*> defaults[] = {
      {MethodParameter, DefaultMethod}, {OpenEndsParameter, "false"},
      {OpeningRadiusParameter, "0"},    {AllowFlippedTrianglesParameter, "false"},
      {SeamStartVertexParameter, "-1"}, {RepairParameter, "true"},
      {RepairVoxelSizeParameter, "0"}};
  for (const auto& [name, value] : defaults)
  {
    if (!parameters->HasParameter(name))
    {
      parameters->SetParameter(name, value);
    }
  }
}

void vtkCylParamLogic::SetProgress(double fraction, const std::string& text)
{
  this->Progress = fraction;
  this->ProgressText = text;
  this->InvokeEvent(vtkCommand::ProgressEvent, &fraction);
  if (this->CancelRequested.exchange(false))
  {
    throw tubular::CancelledError("the run was cancelled");
  }
}

bool vtkCylParamLogic::Parameterize(vtkTubularModelNode* input, vtkTubularParameterNode* parameters,
                                    vtkTubularModelNode* output, vtkTubularModelNode* display)
{
  const tubular::ClearOnExit clearCancel(this->CancelRequested);
  this->ErrorMessage.clear();
  const std::string inputName = input ? input->GetName() : "";
  if (!input || !input->GetPolyData())
  {
    this->ErrorMessage =
        "CylParam: no input model" + (inputName.empty() ? "" : " in '" + inputName + "'");
    return false;
  }
  if (!output)
  {
    this->ErrorMessage = "CylParam: no output model node";
    return false;
  }
  try
  {
    tubular::TubeParameterizationOptions options = optionsFrom(parameters);
    options.progress = [this](double fraction, const std::string& stage)
    { this->SetProgress(fraction, stage); };
    vtkSmartPointer<vtkPolyData> triangles = tubular::trianglesOnly(tubular::chosenSegment(
        input->GetPolyData(), parameters ? parameters->GetParameter(SegmentParameter) : nullptr));
    const tubular::TriangleMesh mesh = tubular::toTriangleMesh(triangles);
    const auto get = [parameters](const char* name) -> const char*
    { return parameters ? parameters->GetParameter(name) : nullptr; };
    const tubular::TubeRepairOptions repair =
        tubular::tubeRepairOptions(get(RepairParameter), get(RepairVoxelSizeParameter));
    tubular::SurfaceRepairReport repairReport;
    const tubular::TubeParameterization result =
        tubular::parameterizeRepairedTube(mesh, options, repair, repairReport);

    vtkSmartPointer<vtkPolyData> parameterized = tubular::parameterizedPolyData(result, triangles);
    tubular::recordRepair(parameterized, repairReport);
    vtkSmartPointer<vtkPolyData> textured;
    if (display)
    {
      textured = tubular::texturedDisplayCopy(parameterized);
    }
    output->SetAndObservePolyData(parameterized);
    output->SetAttribute("CylParam.Method", result.map.method.c_str());
    if (output->GetScene() && input->GetID())
    {
      output->SetNodeReferenceID("CylParam.Input", input->GetID());
    }
    if (display)
    {
      display->SetAndObservePolyData(textured);
      if (display->GetScene() && output->GetScene())
      {
        display->SetNodeReferenceID("CylParam.Parameterized", output->GetID());
      }
    }
    this->CylinderLength = result.map.length;
    this->DistortionDirichlet = result.distortion.totalDirichlet;
    this->DistortionStretch = result.distortion.totalStretch;
    this->DistortionArea = result.distortion.totalArea;
    this->DistortionAngle = result.distortion.totalAngle;
    this->NumberOfFlippedTriangles = static_cast<int>(result.distortion.flippedFaces.size());
    this->NumberOfDegenerateTriangles = static_cast<int>(result.distortion.degenerateFaces.size());
    this->NumberOfFlippedEars = result.tube.flippedEarCount;
    this->Repaired = repairReport.repaired;
    this->RepairDefect = repairReport.repaired ? repairReport.defectAndPlace() : "";
    this->RepairSummary = repairReport.repaired ? repairReport.summary() : "";
    this->RepairMeanDistance = repairReport.meanDistance;
    this->RepairMaxDistance = repairReport.maxDistance;
    this->Report =
        (this->Repaired ? "Surface " + this->RepairSummary + "\n" : "") + describe(result);
    for (const std::string& warning : repairReport.warnings)
    {
      this->Report += "Warning: " + warning + "\n";
    }
    this->SetProgress(1.0, "done");
    return true;
  }
  catch (const tubular::CancelledError&)
  {
    this->ErrorMessage = "CylParam: the run was cancelled; nothing was changed";
  }
  catch (const tubular::TopologyError& error)
  {
    this->ErrorMessage = "CylParam: input '" + inputName + "': " + error.what();
    if (std::string(error.what()).find("closed surface without boundary") != std::string::npos &&
        !parseBoolean(parameters ? parameters->GetParameter(OpenEndsParameter) : nullptr))
    {
      this->ErrorMessage += " (set OpenEnds: --openEnds)";
    }
  }
  catch (const tubular::Error& error)
  {
    this->ErrorMessage = "CylParam: input '" + inputName + "': " + error.what();
  }
  catch (const std::exception& error)
  {
    this->ErrorMessage = "CylParam: input '" + inputName + "': unexpected failure: " + error.what();
  }
  return false;
}
