#include "TubularSSMCommand.h"

#include "CLI/CliCommand.h"
#include "Scene/vtkTubularParameterNode.h"
#include "Scene/vtkTubularScene.h"
#include "Scene/vtkTubularShapeModelNode.h"
#include "TubularSSMXml.h"
#include "vtkTubularSSMLogic.h"

#include <vtkNew.h>

#include <sstream>
#include <vector>

namespace
{

std::string number(double value)
{
  std::ostringstream out;
  out.precision(10);
  out << value;
  return out.str();
}

std::vector<std::string> lines(const char* text)
{
  std::vector<std::string> out;
  std::istringstream in(text ? text : "");
  for (std::string line; std::getline(in, line);)
  {
    if (!line.empty())
    {
      out.push_back(line);
    }
  }
  return out;
}

std::string fillParameters(const tubular::cli::CliModule& cli, vtkTubularParameterNode* p)
{
  using L = vtkTubularSSMLogic;
  const std::pair<const char*, const char*> copies[] = {
      {L::LevelsParameter, "levels"},
      {L::LandmarksParameter, "landmarks"},
      {L::RegularizationParameter, "regularization"},
      {L::CutoffParameter, "cutoff"},
      {L::MaxIterationsParameter, "maxIterations"},
      {L::MethodParameter, "method"},
      {L::InputKindParameter, "inputKind"},
      {L::LabelParameter, "label"},
      {L::ThresholdParameter, "threshold"},
      {L::OpeningRadiusParameter, "openingRadius"},
      {L::RepairResolutionParameter, "repairResolution"},
      {L::ThreadsParameter, "threads"}};
  for (const auto& [parameter, option] : copies)
  {
    p->SetParameter(parameter, cli.text(option).c_str());
  }
  p->SetParameter(L::UniformSamplingParameter, cli.boolean("noUniformSampling") ? "false" : "true");
  p->SetParameter(L::ScalingParameter, cli.boolean("scaling") ? "true" : "false");
  return "";
}

std::string execute(tubular::cli::CommandRun& run)
{
  vtkNew<vtkTubularSSMLogic> logic;
  run.observe(logic, [&logic]() { return std::string(logic->GetProgressText()); });
  vtkNew<vtkTubularShapeModelNode> model;
  model->SetName("ShapeModel");
  run.scene()->AddNode(model);
  const std::string table = run.cli().has("subjectTable") ? run.cli().text("subjectTable") : "";
  const bool built =
      logic->BuildModel(run.cli().text("inputFolder").c_str(), table.c_str(), run.parameters(),
                        run.cli().text("outputFolder").c_str(), model);
  run.report(logic->GetReport());
  if (!built)
  {
    return logic->GetErrorMessage();
  }
  for (const std::string& line : lines(logic->GetSkippedSubjects()))
  {
    run.warn("subject skipped: " + line);
  }
  for (const std::string& line : lines(logic->GetWarnings()))
  {
    run.warn(line);
  }
  run.result("subjectsModelled", std::to_string(logic->GetNumberOfModelledSubjects()));
  run.result("subjectsSkipped", std::to_string(logic->GetNumberOfSkippedSubjects()));
  std::string skipped;
  for (const std::string& line : lines(logic->GetSkippedSubjects()))
  {
    skipped += (skipped.empty() ? "" : "; ") + line;
  }
  run.result("skippedSubjects", skipped);
  run.result("descriptionLength", number(logic->GetDescriptionLength()));
  run.result("subjectsRepaired", std::to_string(logic->GetNumberOfRepairedSubjects()));
  run.result("converged", logic->GetConverged() ? "true" : "false");
  run.result("runSummary", logic->GetSummaryLine());
  if (logic->GetNumberOfSkippedSubjects() > 0)
  {
    run.setExitCode(1);
  }
  return "";
}

} // namespace

int runTubularSSMCommand(int argc, const char* const* argv, tubular::cli::OutputStyle style,
                         std::ostream& out, std::ostream& err)
{
  tubular::cli::CommandDefinition command;
  command.name = "TubularSSM";
  command.xml = kTubularSSMXml;
  command.action = "Modelling";
  command.mainInput = "inputFolder";
  command.fillParameters = [](const tubular::cli::CliModule& cli, vtkTubularParameterNode* p)
  {
    vtkNew<vtkTubularSSMLogic> defaults;
    defaults->SetDefaultParameters(p);
    return fillParameters(cli, p);
  };
  command.execute = execute;
  command.failureExitCode = 2;
  return tubular::cli::runCommand(command, argc, argv, style, out, err);
}
