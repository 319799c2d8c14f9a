#include "PolypCandidatesCommand.h"

#include "CLI/CliCommand.h"
#include "PolypCandidatesXml.h"
#include "Scene/vtkTubularMarkupsNode.h"
#include "Scene/vtkTubularModelNode.h"
#include "Scene/vtkTubularParameterNode.h"
#include "Scene/vtkTubularScene.h"
#include "vtkPolypCandidatesLogic.h"

#include <vtkNew.h>

#include <string>

namespace
{

std::string fillParameters(const tubular::cli::CliModule& cli, vtkTubularParameterNode* parameters)
{
  vtkNew<vtkPolypCandidatesLogic> defaults;
  defaults->SetDefaultParameters(parameters);
  parameters->SetParameter(vtkPolypCandidatesLogic::MinimumSizeParameter,
                           cli.text("minimumSize").c_str());
  parameters->SetParameter(vtkPolypCandidatesLogic::SensitivityParameter,
                           cli.text("sensitivity").c_str());
  parameters->SetParameter(vtkPolypCandidatesLogic::SegmentParameter,
                           std::to_string(cli.integer("segment")).c_str());
  return "";
}

std::string execute(tubular::cli::CommandRun& run)
{
  const tubular::cli::CliModule& cli = run.cli();
  vtkNew<vtkPolypCandidatesLogic> logic;
  run.observe(logic, [&logic]() { return std::string(logic->GetProgressText()); });
  vtkTubularModelNode* input = run.readModel("inputModel");
  vtkNew<vtkTubularMarkupsNode> candidates;
  candidates->SetName("Polyp candidates");
  vtkNew<vtkTubularModelNode> model;
  run.scene()->AddNode(candidates);
  run.scene()->AddNode(model);
  if (!logic->Detect(input, run.parameters(), candidates,
                     cli.has("outputModel") ? model.Get() : nullptr))
  {
    return logic->GetErrorMessage();
  }
  run.result("candidateCount", std::to_string(logic->GetNumberOfCandidates()));
  run.result("regions", std::to_string(logic->GetNumberOfRegions()));
  run.write(candidates, "candidates");
  if (cli.has("outputModel"))
  {
    run.write(model, "outputModel");
  }
  run.report(logic->GetReport());
  return "";
}

} // namespace

int runPolypCandidatesCommand(int argc, const char* const* argv, tubular::cli::OutputStyle style,
                              std::ostream& out, std::ostream& err)
{
  tubular::cli::CommandDefinition command;
  command.name = "PolypCandidates";
  command.xml = kPolypCandidatesXml;
  command.action = "Searching";
  command.mainInput = "inputModel";
  command.fillParameters = fillParameters;
  command.execute = execute;
  return tubular::cli::runCommand(command, argc, argv, style, out, err);
}
