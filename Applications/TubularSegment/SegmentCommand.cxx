#include "SegmentCommand.h"

#include "CLI/CliCommand.h"
#include "IO/MeshIO.h"
#include "Scene/vtkTubularModelNode.h"
#include "Scene/vtkTubularParameterNode.h"
#include "Scene/vtkTubularScene.h"
#include "Scene/vtkTubularTableNode.h"
#include "Scene/vtkTubularVolumeNode.h"
#include "TubularSegmentXml.h"
#include "vtkTubularSegmentationLogic.h"

#include <vtkNew.h>
#include <vtkStringArray.h>
#include <vtkTable.h>

#include <filesystem>

#include <cstdlib>
#include <ostream>
#include <sstream>

namespace
{

using Logic = vtkTubularSegmentationLogic;

std::string number(double value)
{
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}

// Points arrive in LPS (as Slicer sends them); the logic takes RAS.
std::string rasText(const std::array<double, 3>& lps)
{
  return number(-lps[0]) + "," + number(-lps[1]) + "," + number(lps[2]);
}

// Copies the command line onto the parameter node (only what differs from "use the preset");
// returns an error phrase for what the XML cannot express.
std::string fillParameters(const tubular::cli::CliModule& cli, vtkTubularParameterNode* p)
{
  const auto labels = cli.numbers("labels");
  std::string preset = cli.text("preset");
  if (!labels.empty())
  {
    std::string list;
    for (size_t i = 0; i < labels.size(); ++i)
    {
      list += (i ? "," : "") + number(labels[i]);
    }
    p->SetParameter(Logic::LabelsParameter, list.c_str());
    preset = "labels";
  }
  else if (preset == "labels")
  {
    return "the labels preset needs --labels (the label values to segment)";
  }
  p->SetParameter(Logic::PresetParameter, preset.c_str());
  for (const auto& [flag, name] : {std::pair{"lowerThreshold", Logic::LowerThresholdParameter},
                                   std::pair{"upperThreshold", Logic::UpperThresholdParameter}})
  {
    const std::string value = cli.has(flag) ? cli.text(flag) : "";
    if (value == "none")
    {
      p->SetParameter(name, "");
    }
    else if (!value.empty())
    {
      p->SetParameter(name, value.c_str());
    }
  }
  const auto box = cli.numbers("clipBox");
  if (!box.empty())
  {
    if (box.size() != 6)
    {
      return "--clipBox needs 6 numbers: xmin,xmax,ymin,ymax,zmin,zmax (LPS)";
    }
    // LPS to RAS: x and y change sign, so their bounds swap.
    const std::string ras = number(-box[1]) + "," + number(-box[0]) + "," + number(-box[3]) + "," +
                            number(-box[2]) + "," + number(box[4]) + "," + number(box[5]);
    p->SetParameter(Logic::ClipBoxParameter, ras.c_str());
  }
  const auto seed = cli.points("seed");
  if (!seed.empty())
  {
    p->SetParameter(Logic::SeedPointParameter, rasText(seed.front()).c_str());
  }
  if (cli.integer("minimumComponentSize") >= 0)
  {
    p->SetParameter(Logic::MinimumComponentSizeParameter,
                    std::to_string(cli.integer("minimumComponentSize")).c_str());
  }
  if (cli.integer("closingIterations") >= 0)
  {
    p->SetParameter(Logic::ClosingIterationsParameter,
                    std::to_string(cli.integer("closingIterations")).c_str());
  }
  if (cli.text("component") != "preset")
  {
    p->SetParameter(Logic::ComponentParameter, cli.text("component").c_str());
  }
  if (cli.text("cavities") != "preset")
  {
    p->SetParameter(Logic::FillCavitiesParameter,
                    cli.text("cavities") == "fill" ? "true" : "false");
  }
  if (cli.text("manifoldRepair") != "preset")
  {
    p->SetParameter(Logic::ManifoldRepairParameter, cli.text("manifoldRepair").c_str());
  }
  const std::string fluid = cli.text("taggedFluid");
  if (fluid != "preset")
  {
    char* end = nullptr;
    std::strtod(fluid.c_str(), &end);
    if (fluid != "none" && (fluid.empty() || *end))
    {
      return "--taggedFluid expects a value in HU, none, or preset; got '" + fluid + "'";
    }
    p->SetParameter(Logic::TaggedFluidParameter, fluid.c_str());
  }
  if (cli.number("segmentMinimumVolume") >= 0.0)
  {
    p->SetParameter(Logic::SegmentMinimumVolumeParameter,
                    number(cli.number("segmentMinimumVolume")).c_str());
  }
  if (cli.boolean("noRepair"))
  {
    p->SetParameter(Logic::RepairHandlesParameter, "false");
  }
  if (cli.number("smoothing") < 0.0 && cli.number("smoothing") != -1.0)
  {
    return "--smoothing must be from 0 to 1, or -1 for the preset's";
  }
  if (cli.number("smoothing") >= 0.0)
  {
    p->SetParameter(Logic::SmoothingParameter, number(cli.number("smoothing")).c_str());
  }
  p->SetParameter(Logic::TargetTrianglesParameter,
                  std::to_string(cli.integer("targetTriangles")).c_str());
  const auto openings = cli.points("openingPoints");
  if (!openings.empty())
  {
    if (openings.size() != 2)
    {
      return "--openingPoint must be given exactly twice (once per end)";
    }
    p->SetParameter(Logic::OpeningPointsParameter,
                    (rasText(openings[0]) + "," + rasText(openings[1])).c_str());
  }
  if (cli.text("opening") != "preset")
  {
    p->SetParameter(Logic::OpeningParameter, cli.text("opening").c_str());
  }
  p->SetParameter(Logic::OpeningRadiusParameter, number(cli.number("openingRadius")).c_str());
  return "";
}

// "<stem>-<suffix><extension>" beside `path`.
std::string siblingPath(const std::string& path, const std::string& suffix)
{
  const std::string extension = tubular::fileExtension(path);
  return path.substr(0, path.size() - extension.size()) + "-" + suffix + extension;
}

std::string candidatesTablePath(const std::string& output)
{
  const std::string extension = tubular::fileExtension(output);
  return output.substr(0, output.size() - extension.size()) + "-candidates.csv";
}

// With --candidates: one surface per threshold and the table.
std::vector<std::string> candidateOutputs(const tubular::cli::CliModule& cli)
{
  std::vector<std::string> paths;
  const std::string output = cli.text("outputModel");
  for (const double threshold : cli.numbers("candidates"))
  {
    paths.push_back(siblingPath(output, number(threshold)));
  }
  if (!paths.empty())
  {
    paths.push_back(candidatesTablePath(output));
  }
  return paths;
}

void addResults(tubular::cli::CommandRun& run, Logic* logic)
{
  run.report(logic->GetReport());
  run.result("triangles", std::to_string(logic->GetNumberOfTriangles()));
  run.result("boundaries", std::to_string(logic->GetNumberOfBoundaries()));
  run.result("genus", std::to_string(logic->GetGenus()));
  run.result("segments", std::to_string(logic->GetNumberOfSegments()));
  run.result("segmentGaps", logic->GetSegmentGaps());
}

std::string compareCandidates(tubular::cli::CommandRun& run, Logic* logic,
                              vtkTubularVolumeNode* volume)
{
  const auto candidates = run.cli().numbers("candidates");
  std::string list;
  for (size_t i = 0; i < candidates.size(); ++i)
  {
    list += (i ? "," : "") + number(candidates[i]);
  }
  vtkNew<vtkTubularTableNode> table;
  run.scene()->AddNode(table);
  if (!logic->CompareThresholds(volume, run.parameters(), list.c_str(), run.scene(), table))
  {
    return logic->GetErrorMessage();
  }
  const std::vector<std::string> paths = candidateOutputs(run.cli());
  vtkTable* rows = table->GetTable();
  vtkStringArray* models = vtkStringArray::SafeDownCast(rows->GetColumnByName("model"));
  int written = 0;
  for (vtkIdType r = 0; r < rows->GetNumberOfRows(); ++r)
  {
    const std::string id = models->GetValue(r);
    if (id.empty())
    {
      continue;
    }
    const std::string& path = paths[static_cast<size_t>(r)];
    run.writeTo(run.scene()->GetNodeByID(id.c_str()), path);
    models->SetValue(r, std::filesystem::path(path).filename().string());
    ++written;
  }
  run.writeTo(table, paths.back());
  addResults(run, logic);
  run.report("wrote " + paths.back() + " and " + std::to_string(written) + " candidate surface" +
             (written == 1 ? "" : "s") + "\n");
  return "";
}

std::string execute(tubular::cli::CommandRun& run)
{
  vtkNew<Logic> logic;
  run.observe(logic, [&logic]() { return std::string(logic->GetProgressText()); });
  const bool labels =
      std::string(run.parameters()->GetParameter(Logic::PresetParameter)) == "labels";
  vtkTubularVolumeNode* volume = run.readVolume("inputVolume", labels);
  if (!run.cli().numbers("candidates").empty())
  {
    return compareCandidates(run, logic, volume);
  }
  vtkNew<vtkTubularModelNode> output;
  run.scene()->AddNode(output);
  if (!logic->Segment(volume, run.parameters(), output))
  {
    return logic->GetErrorMessage();
  }
  run.write(output, "outputModel");
  addResults(run, logic);
  return "";
}

} // namespace

int runSegmentCommand(int argc, const char* const* argv, tubular::cli::OutputStyle style,
                      std::ostream& out, std::ostream& err)
{
  tubular::cli::CommandDefinition command;
  command.name = "TubularSegment";
  command.xml = kTubularSegmentXml;
  command.action = "Segmenting";
  command.mainInput = "inputVolume";
  command.fillParameters = fillParameters;
  command.extraOutputs = candidateOutputs;
  command.execute = execute;
  return tubular::cli::runCommand(command, argc, argv, style, out, err);
}
