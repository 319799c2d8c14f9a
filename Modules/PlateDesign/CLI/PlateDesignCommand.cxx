#include "PlateDesignCommand.h"

#include "CLI/CliCommand.h"
#include "PlateDesignXml.h"
#include "Scene/vtkTubularParameterNode.h"
#include "Scene/vtkTubularPlateSetNode.h"
#include "Scene/vtkTubularScene.h"
#include "vtkPlateDesignLogic.h"

#include <vtkNew.h>

#include <sstream>

namespace
{

std::string number(double value)
{
  std::ostringstream out;
  out.precision(10);
  out << value;
  return out.str();
}

std::string fillParameters(const tubular::cli::CliModule& cli, vtkTubularParameterNode* p)
{
  using L = vtkPlateDesignLogic;
  const std::pair<const char*, const char*> copies[] = {
      {L::RegionBoxParameter, "regionBox"}, {L::RegionMaskParameter, "regionMask"},
      {L::PlatesParameter, "plates"},       {L::MaxPlatesParameter, "maxPlates"},
      {L::RestartsParameter, "restarts"},   {L::SeedParameter, "seed"},
      {L::ThicknessParameter, "thickness"}, {L::GapParameter, "gap"}};
  for (const auto& [parameter, option] : copies)
  {
    p->SetParameter(parameter, cli.text(option).c_str());
  }
  p->SetParameter(L::RegionCurveParameter,
                  cli.has("regionCurve") ? cli.text("regionCurve").c_str() : "");
  p->SetParameter(L::PicturesParameter, cli.boolean("noPictures") ? "false" : "true");
  return "";
}

std::string execute(tubular::cli::CommandRun& run)
{
  vtkNew<vtkPlateDesignLogic> logic;
  run.observe(logic, [&logic]() { return std::string(logic->GetProgressText()); });
  vtkNew<vtkTubularPlateSetNode> plates;
  plates->SetName("Plates");
  run.scene()->AddNode(plates);
  const bool done = logic->DesignPlates(run.cli().text("modelFolder").c_str(), run.parameters(),
                                        run.cli().text("outputFolder").c_str(), plates);
  run.report(logic->GetReport());
  if (!done)
  {
    return logic->GetErrorMessage();
  }
  run.result("subjects", std::to_string(logic->GetNumberOfSubjects()));
  run.result("regionLandmarks", std::to_string(logic->GetNumberOfRegionLandmarks()));
  run.result("e90", number(logic->GetE90()));
  return "";
}

} // namespace

int runPlateDesignCommand(int argc, const char* const* argv, tubular::cli::OutputStyle style,
                          std::ostream& out, std::ostream& err)
{
  tubular::cli::CommandDefinition command;
  command.name = "PlateDesign";
  command.xml = kPlateDesignXml;
  command.action = "Designing plates for";
  command.mainInput = "modelFolder";
  command.fillParameters = [](const tubular::cli::CliModule& cli, vtkTubularParameterNode* p)
  {
    vtkNew<vtkPlateDesignLogic> defaults;
    defaults->SetDefaultParameters(p);
    return fillParameters(cli, p);
  };
  command.renders = [](const tubular::cli::CliModule& cli) { return !cli.boolean("noPictures"); };
  command.execute = execute;
  return tubular::cli::runCommand(command, argc, argv, style, out, err);
}
