#include "SegmentCommand.h"

#include "CLI/CliModule.h"
#include "Scene/vtkTubularParameterNode.h"
#include "TubularSegmentXml.h"
#include "vtkTubularSegmentationLogic.h"

#include <vtkNew.h>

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
  if (cli.number("smoothing") >= 0.0)
  {
    p->SetParameter(Logic::SmoothingParameter, number(cli.number("smoothing")).c_str());
  }
  if (cli.integer("targetTriangles") < 0)
  {
    return "--targetTriangles must not be negative";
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

} // namespace

int runSegmentCommand(int argc, const char* const* argv, tubular::cli::OutputStyle style,
                      std::ostream& out, std::ostream& err)
{
  tubular::cli::CliModule cli(kTubularSegmentXml);
  int exitCode = 0;
  if (!cli.parse(argc, argv, out, err, exitCode))
  {
    return exitCode;
  }
  vtkNew<Logic> logic;
  vtkNew<vtkTubularParameterNode> parameters;
  const std::string problem = fillParameters(cli, parameters);
  if (!problem.empty())
  {
    err << (argc > 0 ? argv[0] : "TubularSegment") << ": " << problem << "\n";
    return 2;
  }
  const std::string input = cli.text("inputVolume"), output = cli.text("outputModel");
  const auto candidates = cli.numbers("candidates");
  tubular::cli::CommandProgress progress(style, out, err, "TubularSegment", "Segmenting " + input);
  progress.observe(logic, [&logic]() { return std::string(logic->GetProgressText()); });
  bool ok;
  if (candidates.empty())
  {
    ok = logic->SegmentFile(input, parameters, output,
                            std::string(parameters->GetParameter(Logic::PresetParameter)) ==
                                "labels");
  }
  else
  {
    std::string list;
    for (size_t i = 0; i < candidates.size(); ++i)
    {
      list += (i ? "," : "") + number(candidates[i]);
    }
    ok = logic->CompareThresholdsFile(input, parameters, list.c_str(), output);
  }
  progress.finish();
  if (!ok)
  {
    err << logic->GetErrorMessage() << std::endl;
    return 1;
  }
  if (style == tubular::cli::OutputStyle::Shell)
  {
    out << logic->GetReport();
  }
  try
  {
    cli.writeReturnParameters({{"triangles", std::to_string(logic->GetNumberOfTriangles())},
                               {"boundaries", std::to_string(logic->GetNumberOfBoundaries())},
                               {"genus", std::to_string(logic->GetGenus())}});
  }
  catch (const std::exception& error)
  {
    err << "TubularSegment: " << error.what() << std::endl;
    return 1;
  }
  return 0;
}
