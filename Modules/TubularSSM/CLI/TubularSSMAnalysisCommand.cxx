#include "TubularSSMAnalysisCommand.h"

#include "CLI/CliCommand.h"
#include "Scene/vtkTubularParameterNode.h"
#include "TubularSSMAnalysisXml.h"
#include "vtkTubularSSMAnalysisLogic.h"

#include <vtkNew.h>

#include <sstream>

namespace
{

std::string fillParameters(const tubular::cli::CliModule& cli, vtkTubularParameterNode* p)
{
  using L = vtkTubularSSMAnalysisLogic;
  const std::pair<const char*, const char*> copies[] = {{L::GroupAParameter, "groupA"},
                                                        {L::GroupBParameter, "groupB"},
                                                        {L::TestParameter, "test"},
                                                        {L::PermutationsParameter, "permutations"},
                                                        {L::AlphaParameter, "alpha"},
                                                        {L::SeedParameter, "seed"},
                                                        {L::ModesParameter, "modes"},
                                                        {L::SamplesParameter, "samples"},
                                                        {L::ShapeModesParameter, "shapeModes"},
                                                        {L::ThreadsParameter, "threads"},
                                                        {L::CovariateParameter, "covariate"}};
  for (const auto& [parameter, option] : copies)
  {
    p->SetParameter(parameter, cli.text(option).c_str());
  }
  p->SetParameter(L::QualityParameter, cli.boolean("noQuality") ? "false" : "true");
  p->SetParameter(L::PicturesParameter, cli.boolean("noPictures") ? "false" : "true");
  return "";
}

std::string execute(tubular::cli::CommandRun& run)
{
  vtkNew<vtkTubularSSMAnalysisLogic> logic;
  run.observe(logic, [&logic]() { return std::string(logic->GetProgressText()); });
  const std::string table = run.cli().has("subjectTable") ? run.cli().text("subjectTable") : "";
  const bool done = logic->Analyze(run.cli().text("modelFolder").c_str(), table.c_str(),
                                   run.parameters(), run.cli().text("outputFolder").c_str());
  run.report(logic->GetReport());
  if (!done)
  {
    return logic->GetErrorMessage();
  }
  std::istringstream warnings(logic->GetWarnings());
  for (std::string line; std::getline(warnings, line);)
  {
    run.warn(line);
  }
  run.result("comparisons", std::to_string(logic->GetNumberOfComparisons()));
  run.result("discoveries", std::to_string(logic->GetNumberOfDiscoveries()));
  return "";
}

} // namespace

int runTubularSSMAnalysisCommand(int argc, const char* const* argv, tubular::cli::OutputStyle style,
                                 std::ostream& out, std::ostream& err)
{
  tubular::cli::CommandDefinition command;
  command.name = "TubularSSMAnalysis";
  command.xml = kTubularSSMAnalysisXml;
  command.action = "Analyzing";
  command.mainInput = "modelFolder";
  command.fillParameters = [](const tubular::cli::CliModule& cli, vtkTubularParameterNode* p)
  {
    vtkNew<vtkTubularSSMAnalysisLogic> defaults;
    defaults->SetDefaultParameters(p);
    return fillParameters(cli, p);
  };
  command.renders = [](const tubular::cli::CliModule& cli) { return !cli.boolean("noPictures"); };
  command.execute = execute;
  return tubular::cli::runCommand(command, argc, argv, style, out, err);
}
