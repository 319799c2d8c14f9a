#include "VirtualDissectionCommand.h"

#include "CLI/CliCommand.h"
#include "Core/Errors.h"
#include "Scene/vtkTubularMarkupsNode.h"
#include "Scene/vtkTubularModelNode.h"
#include "Scene/vtkTubularParameterNode.h"
#include "Scene/vtkTubularScene.h"
#include "VirtualDissectionXml.h"
#include "vtkVirtualDissectionLogic.h"

#include <vtkNew.h>
#include <vtkPolyData.h>

#include <ostream>
#include <sstream>

namespace
{

std::string triple(const double value[3])
{
  std::ostringstream out;
  out.precision(8);
  out << value[0] << "," << value[1] << "," << value[2];
  return out.str();
}

// Settings and the combinations the XML cannot express, checked before any work.
std::string fillParameters(const tubular::cli::CliModule& cli, vtkTubularParameterNode* parameters)
{
  vtkNew<vtkVirtualDissectionLogic> defaults;
  defaults->SetDefaultParameters(parameters);
  parameters->SetParameter(vtkVirtualDissectionLogic::MethodParameter, cli.text("method").c_str());
  parameters->SetParameter(vtkVirtualDissectionLogic::MillimetresParameter,
                           cli.boolean("millimetres") ? "true" : "false");
  parameters->SetParameter(vtkVirtualDissectionLogic::SegmentParameter,
                           std::to_string(cli.integer("segment")).c_str());
  parameters->SetParameter(vtkVirtualDissectionLogic::StripsParameter,
                           std::to_string(cli.integer("strips")).c_str());
  parameters->SetParameter(vtkVirtualDissectionLogic::StripOverlapParameter,
                           cli.text("stripOverlap").c_str());
  parameters->SetParameter(vtkVirtualDissectionLogic::RepairParameter,
                           cli.boolean("noRepair") ? "false" : "true");
  parameters->SetParameter(vtkVirtualDissectionLogic::RepairVoxelSizeParameter,
                           cli.text("repairVoxelSize").c_str());
  parameters->SetParameter(vtkVirtualDissectionLogic::OpenEndsParameter,
                           cli.boolean("openEnds") ? "true" : "false");
  parameters->SetParameter(vtkVirtualDissectionLogic::OpeningRadiusParameter,
                           cli.text("openingRadius").c_str());
  const auto openingPoints = cli.points("openingPoints");
  if (!openingPoints.empty())
  {
    if (openingPoints.size() != 2)
    {
      return "--openingPoint must be given exactly twice (once per end)";
    }
    std::ostringstream text;
    text.precision(17);
    for (const auto& lps : openingPoints) // the scene is RAS
    {
      text << (text.tellp() > 0 ? "," : "") << -lps[0] << "," << -lps[1] << "," << lps[2];
    }
    parameters->SetParameter(vtkVirtualDissectionLogic::OpeningPointsParameter, text.str().c_str());
  }
  const auto pixel = cli.numbers("queryPixel");
  if (!pixel.empty() && pixel.size() != 2)
  {
    return "--query-pixel expects X,Y";
  }
  if (cli.has("cameraImage") && pixel.empty() && cli.points("queryPoint").empty())
  {
    return "--cameraImage needs --query-pixel or --query-point";
  }
  return "";
}

std::string execute(tubular::cli::CommandRun& run)
{
  const tubular::cli::CliModule& cli = run.cli();
  vtkNew<vtkVirtualDissectionLogic> logic;
  run.observe(logic, [&logic]() { return std::string(logic->GetProgressText()); });
  vtkTubularModelNode* input = run.readModel("inputModel");
  vtkNew<vtkTubularModelNode> flat, centrelineModel;
  vtkNew<vtkTubularMarkupsNode> centreline;
  centreline->SetName("Centreline");
  run.scene()->AddNode(flat);
  run.scene()->AddNode(centreline);
  run.scene()->AddNode(centrelineModel);
  if (!logic->Unfold(input, run.parameters(), flat, centreline, centrelineModel))
  {
    return logic->GetErrorMessage();
  }
  run.result("cylinderLength", std::to_string(logic->GetCylinderLength()));
  run.result("segments", std::to_string(logic->GetSegmentCount()));
  run.result("segmentLengths", logic->GetSegmentLengths());
  run.result("segmentGaps", logic->GetSegmentGaps());
  run.result("repaired", logic->GetRepaired() ? "true" : "false");
  run.result("repairDefect", logic->GetRepairDefect());
  run.result("repairMeanDistance", std::to_string(logic->GetRepairMeanDistance()));
  run.result("repairMaxDistance", std::to_string(logic->GetRepairMaxDistance()));
  if (logic->GetRepaired())
  {
    run.warn(std::string("input ") + logic->GetRepairSummary());
  }
  run.result("highDistortionFraction", std::to_string(logic->GetHighDistortionFraction()));
  run.result("distortionWarning", logic->GetDistortionWarning());
  if (*logic->GetDistortionWarning())
  {
    run.warn(logic->GetDistortionWarning());
  }
  const int width = cli.integer("imageWidth"), height = cli.integer("imageHeight");
  bool queried = false;
  if (!cli.points("queryPoint").empty())
  {
    const auto lps = cli.points("queryPoint").front();
    const double ras[3] = {-lps[0], -lps[1], lps[2]};
    if (!logic->QueryPoint(flat, centreline, width, height, ras))
    {
      return logic->GetErrorMessage();
    }
    int found[2];
    logic->GetPixel(found);
    run.result("pointPixel", std::to_string(found[0]) + "," + std::to_string(found[1]));
    queried = true;
  }
  const auto pixel = cli.numbers("queryPixel");
  if (pixel.size() == 2)
  {
    if (!logic->QueryPixel(flat, centreline, width, height, static_cast<int>(pixel[0]),
                           static_cast<int>(pixel[1])))
    {
      return logic->GetErrorMessage();
    }
    queried = true;
  }
  if (queried)
  {
    double value[3];
    logic->GetSurfacePoint(value);
    run.result("surfacePointRAS", triple(value));
    logic->GetCentrelinePoint(value);
    run.result("centerlinePointRAS", triple(value));
    logic->GetCameraPosition(value);
    run.result("cameraPositionRAS", triple(value));
    logic->GetCameraFocalPoint(value);
    run.result("cameraFocalPointRAS", triple(value));
    logic->GetCameraViewUp(value);
    run.result("cameraViewUpRAS", triple(value));
    run.result("cameraFallback", logic->GetCameraFallback() ? "true" : "false");
  }
  if (cli.has("flatImage"))
  {
    run.stage("rendering the flat view");
    if (!logic->RenderFlatView(flat, width, height, cli.text("overlay").c_str(),
                               run.stagedPath(cli.text("flatImage")).c_str()))
    {
      return logic->GetErrorMessage();
    }
  }
  if (cli.has("cameraImage"))
  {
    run.stage("rendering the camera view");
    if (!logic->RenderCameraView(flat, 640, 480, run.stagedPath(cli.text("cameraImage")).c_str()))
    {
      return logic->GetErrorMessage();
    }
  }
  run.write(flat, "flatModel");
  if (cli.has("centerline"))
  {
    run.write(centreline, "centerline");
  }
  if (cli.has("centerlineModel"))
  {
    run.write(centrelineModel, "centerlineModel");
  }
  run.report(logic->GetReport());
  return "";
}

} // namespace

int runVirtualDissectionCommand(int argc, const char* const* argv, tubular::cli::OutputStyle style,
                                std::ostream& out, std::ostream& err)
{
  tubular::cli::CommandDefinition command;
  command.name = "VirtualDissection";
  command.xml = kVirtualDissectionXml;
  command.action = "Unfolding";
  command.mainInput = "inputModel";
  command.fillParameters = fillParameters;
  command.renders = [](const tubular::cli::CliModule& cli)
  { return cli.has("flatImage") || cli.has("cameraImage"); };
  command.execute = execute;
  return tubular::cli::runCommand(command, argc, argv, style, out, err);
}
