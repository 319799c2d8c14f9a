#include "ColonRegistrationCommand.h"

#include "CLI/CliCommand.h"
#include "ColonRegistrationXml.h"
#include "IO/MarkupsIO.h"
#include "Scene/vtkTubularMarkupsNode.h"
#include "Scene/vtkTubularModelNode.h"
#include "Scene/vtkTubularParameterNode.h"
#include "Scene/vtkTubularScene.h"
#include "vtkColonRegistrationLogic.h"

#include <vtkNew.h>

#include <sstream>
#include <string>

namespace
{

std::string fillParameters(const tubular::cli::CliModule& cli, vtkTubularParameterNode* parameters)
{
  vtkNew<vtkColonRegistrationLogic> defaults;
  defaults->SetDefaultParameters(parameters);
  parameters->SetParameter(vtkColonRegistrationLogic::MethodParameter, cli.text("method").c_str());
  parameters->SetParameter(vtkColonRegistrationLogic::LevelsParameter,
                           std::to_string(cli.integer("levels")).c_str());
  parameters->SetParameter(vtkColonRegistrationLogic::SourceSegmentParameter,
                           std::to_string(cli.integer("sourceSegment")).c_str());
  parameters->SetParameter(vtkColonRegistrationLogic::TargetSegmentParameter,
                           std::to_string(cli.integer("targetSegment")).c_str());
  return "";
}

std::string number(double value)
{
  std::ostringstream text;
  text.precision(6);
  text << value;
  return text.str();
}

std::string execute(tubular::cli::CommandRun& run)
{
  const tubular::cli::CliModule& cli = run.cli();
  vtkNew<vtkColonRegistrationLogic> logic;
  run.observe(logic, [&logic]() { return std::string(logic->GetProgressText()); });
  vtkTubularModelNode* source = run.readModel("sourceModel");
  vtkTubularModelNode* target = run.readModel("targetModel");
  run.stage("reading " + cli.text("sourcePoints"));
  vtkSmartPointer<vtkTubularMarkupsNode> points = tubular::readMarkups(cli.text("sourcePoints"));
  run.scene()->AddNode(points);
  vtkNew<vtkTubularMarkupsNode> mapped;
  mapped->SetName("Target points");
  vtkNew<vtkTubularModelNode> sourceFlat, targetFlat;
  for (vtkTubularNode* node :
       {static_cast<vtkTubularNode*>(mapped.Get()), static_cast<vtkTubularNode*>(sourceFlat.Get()),
        static_cast<vtkTubularNode*>(targetFlat.Get())})
  {
    run.scene()->AddNode(node);
  }
  if (!logic->RegisterColons(source, target, run.parameters(), points, mapped,
                       cli.has("sourceFlatModel") ? sourceFlat.Get() : nullptr,
                       cli.has("targetFlatModel") ? targetFlat.Get() : nullptr))
  {
    return logic->GetErrorMessage();
  }
  run.result("axialOffset", number(logic->GetAxialOffset()));
  run.result("angularOffset", number(logic->GetAngularOffset()));
  run.result("twistRange", number(logic->GetTwistRange()));
  run.result("meanResidual", number(logic->GetMeanResidual()));
  run.result("correlation", number(logic->GetCorrelation()));
  run.result("poorMatch", logic->GetPoorMatch() ? "true" : "false");
  run.result("reversed", logic->GetReversed() ? "true" : "false");
  run.result("uncertainPoints", std::to_string(logic->GetNumberOfUncertainPoints()));
  if (logic->GetPoorMatch())
  {
    run.warn("the two colons share too little structure: a poor match, the target points are "
             "not to be trusted");
  }
  if (cli.has("registrationImage"))
  {
    run.stage("drawing the registration image");
    if (!logic->WriteImage(run.stagedPath(cli.text("registrationImage")).c_str()))
    {
      return logic->GetErrorMessage();
    }
  }
  run.write(mapped, "targetPoints");
  if (cli.has("sourceFlatModel"))
  {
    run.write(sourceFlat, "sourceFlatModel");
  }
  if (cli.has("targetFlatModel"))
  {
    run.write(targetFlat, "targetFlatModel");
  }
  run.report(logic->GetReport());
  return "";
}

} // namespace

int runColonRegistrationCommand(int argc, const char* const* argv, tubular::cli::OutputStyle style,
                                std::ostream& out, std::ostream& err)
{
  tubular::cli::CommandDefinition command;
  command.name = "ColonRegistration";
  command.xml = kColonRegistrationXml;
  command.action = "Registering";
  command.mainInput = "sourceModel";
  command.fillParameters = fillParameters;
  command.execute = execute;
  return tubular::cli::runCommand(command, argc, argv, style, out, err);
}
