#include "CylParamCommand.h"

#include "CLI/CliCommand.h"
#include "CylParamXml.h"
#include "Scene/vtkTubularModelNode.h"
#include "Scene/vtkTubularParameterNode.h"
#include "Scene/vtkTubularScene.h"
#include "vtkCylParamLogic.h"

#include <vtkNew.h>

#include <ostream>
#include <sstream>

namespace
{

// Points arrive in the XML's coordinate system (LPS, as Slicer sends them); the scene is RAS.
std::string rasText(const std::array<double, 3>& lps)
{
  std::ostringstream out;
  out.precision(17);
  out << -lps[0] << "," << -lps[1] << "," << lps[2];
  return out.str();
}

std::string number(double value)
{
  std::ostringstream out;
  out.precision(10);
  out << value;
  return out.str();
}

// Copies the command line's settings onto the module's parameter node; returns an error
// phrase for combinations the XML cannot express.
std::string fillParameters(const tubular::cli::CliModule& cli, vtkTubularParameterNode* parameters)
{
  parameters->SetParameter(vtkCylParamLogic::MethodParameter, cli.text("method").c_str());
  parameters->SetParameter(vtkCylParamLogic::OpenEndsParameter,
                           cli.boolean("openEnds") ? "true" : "false");
  parameters->SetParameter(vtkCylParamLogic::OpeningRadiusParameter,
                           cli.text("openingRadius").c_str());
  parameters->SetParameter(vtkCylParamLogic::AllowFlippedTrianglesParameter,
                           cli.boolean("allowFlippedTriangles") ? "true" : "false");
  parameters->SetParameter(vtkCylParamLogic::SegmentParameter,
                           std::to_string(cli.integer("segment")).c_str());
  parameters->SetParameter(vtkCylParamLogic::RepairParameter,
                           cli.boolean("noRepair") ? "false" : "true");
  parameters->SetParameter(vtkCylParamLogic::RepairVoxelSizeParameter,
                           cli.text("repairVoxelSize").c_str());
  const auto openingPoints = cli.points("openingPoints");
  if (!openingPoints.empty())
  {
    if (openingPoints.size() != 2)
    {
      return "--openingPoint must be given exactly twice (once per end)";
    }
    parameters->SetParameter(vtkCylParamLogic::OpeningPointsParameter,
                             (rasText(openingPoints[0]) + "," + rasText(openingPoints[1])).c_str());
  }
  const auto first = cli.points("firstEndPoint");
  if (!first.empty())
  {
    parameters->SetParameter(vtkCylParamLogic::FirstEndPointParameter,
                             rasText(first.front()).c_str());
  }
  const auto vertices = cli.numbers("pinVertices");
  const auto positions = cli.numbers("pinPositions");
  if (positions.size() != 2 * vertices.size())
  {
    return "--pinPositions needs an angle and an axial coordinate for each of the " +
           std::to_string(vertices.size()) + " --pinVertices";
  }
  std::string pins;
  for (size_t i = 0; i < vertices.size(); ++i)
  {
    pins += (i ? ";" : "") + std::to_string(static_cast<long>(vertices[i])) + "," +
            number(positions[2 * i]) + "," + number(positions[2 * i + 1]);
  }
  parameters->SetParameter(vtkCylParamLogic::PinsParameter, pins.c_str());
  return "";
}

// Reads the input, parameterizes it on scene nodes and writes the outputs.
std::string execute(tubular::cli::CommandRun& run)
{
  vtkNew<vtkCylParamLogic> logic;
  run.observe(logic, [&logic]() { return std::string(logic->GetProgressText()); });
  vtkTubularModelNode* input = run.readModel("inputModel");
  vtkNew<vtkTubularModelNode> output, display;
  output->SetName(run.cli().text("outputModel").c_str());
  run.scene()->AddNode(output);
  const bool wantsDisplay = run.cli().has("displayModel");
  if (wantsDisplay)
  {
    run.scene()->AddNode(display);
  }
  if (!logic->Parameterize(input, run.parameters(), output, wantsDisplay ? display.Get() : nullptr))
  {
    return logic->GetErrorMessage();
  }
  if (logic->GetRepaired())
  {
    run.warn(std::string("input ") + logic->GetRepairSummary());
  }
  run.write(output, "outputModel");
  if (wantsDisplay)
  {
    run.write(display, "displayModel");
  }
  run.report(logic->GetReport());
  run.result("cylinderLength", number(logic->GetCylinderLength()));
  run.result("distortionDirichlet", number(logic->GetDistortionDirichlet()));
  run.result("distortionStretch", number(logic->GetDistortionStretch()));
  run.result("distortionArea", number(logic->GetDistortionArea()));
  run.result("distortionAngle", number(logic->GetDistortionAngle()));
  run.result("flippedTriangles", std::to_string(logic->GetNumberOfFlippedTriangles()));
  run.result("flippedEars", std::to_string(logic->GetNumberOfFlippedEars()));
  run.result("repaired", logic->GetRepaired() ? "true" : "false");
  run.result("repairDefect", logic->GetRepairDefect());
  run.result("repairMeanDistance", number(logic->GetRepairMeanDistance()));
  run.result("repairMaxDistance", number(logic->GetRepairMaxDistance()));
  return "";
}

} // namespace

int runCylParamCommand(int argc, const char* const* argv, tubular::cli::OutputStyle style,
                       std::ostream& out, std::ostream& err)
{
  tubular::cli::CommandDefinition command;
  command.name = "CylParam";
  command.xml = kCylParamXml;
  command.action = "Parameterizing";
  command.mainInput = "inputModel";
  command.fillParameters = [](const tubular::cli::CliModule& cli, vtkTubularParameterNode* p)
  {
    vtkNew<vtkCylParamLogic> defaults;
    defaults->SetDefaultParameters(p);
    return fillParameters(cli, p);
  };
  command.execute = execute;
  return tubular::cli::runCommand(command, argc, argv, style, out, err);
}
