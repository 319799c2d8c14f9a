#include "VirtualDissectionCommand.h"

#include "CLI/CliModule.h"
#include "Core/Errors.h"
#include "IO/MarkupsIO.h"
#include "IO/MeshIO.h"
#include "Scene/vtkTubularMarkupsNode.h"
#include "Scene/vtkTubularModelNode.h"
#include "Scene/vtkTubularParameterNode.h"
#include "Scene/vtkTubularScene.h"
#include "VirtualDissectionXml.h"
#include "vtkVirtualDissectionLogic.h"

#include <vtkNew.h>
#include <vtkPolyData.h>

#include <algorithm>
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

bool endsWith(const std::string& text, const std::string& suffix)
{
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// The output names, checked before any work: known extensions, none of them the input.
std::string checkOutputs(const tubular::cli::CliModule& cli)
{
  const auto known = tubular::surfaceFileExtensions();
  const std::string input = cli.text("inputModel");
  for (const char* name : {"flatModel", "centerlineModel"})
  {
    if (cli.has(name) && std::find(known.begin(), known.end(),
                                   tubular::fileExtension(cli.text(name))) == known.end())
    {
      return "output '" + cli.text(name) +
             "': unknown surface file extension (use .vtk .vtp .stl .ply .obj)";
    }
  }
  for (const char* name : {"flatImage", "cameraImage"})
  {
    if (cli.has(name) && tubular::fileExtension(cli.text(name)) != ".png")
    {
      return "output '" + cli.text(name) + "': images are written as .png";
    }
  }
  if (cli.has("centerline") && !endsWith(cli.text("centerline"), ".mrk.json"))
  {
    return "output '" + cli.text("centerline") + "': the centreline is written as .mrk.json";
  }
  for (const char* name :
       {"flatModel", "centerlineModel", "flatImage", "cameraImage", "centerline"})
  {
    if (cli.has(name) && cli.text(name) == input)
    {
      return "output '" + input + "' is the input file; choose another name";
    }
  }
  return "";
}

} // namespace

int runVirtualDissectionCommand(int argc, const char* const* argv, tubular::cli::OutputStyle style,
                                std::ostream& out, std::ostream& err)
{
  tubular::cli::CliModule cli(kVirtualDissectionXml);
  int exitCode = 0;
  if (!cli.parse(argc, argv, out, err, exitCode))
  {
    return exitCode;
  }
  const std::string program = argc > 0 ? argv[0] : "VirtualDissection";
  const std::string problem = checkOutputs(cli);
  const auto pixel = cli.numbers("queryPixel");
  if (!problem.empty() || (!pixel.empty() && pixel.size() != 2))
  {
    err << program << ": " << (problem.empty() ? "--query-pixel expects X,Y" : problem) << "\n";
    return 2;
  }

  vtkNew<vtkVirtualDissectionLogic> logic;
  vtkNew<vtkTubularParameterNode> parameters;
  logic->SetDefaultParameters(parameters);
  parameters->SetParameter(vtkVirtualDissectionLogic::MethodParameter, cli.text("method").c_str());
  parameters->SetParameter(vtkVirtualDissectionLogic::MillimetresParameter,
                           cli.boolean("millimetres") ? "true" : "false");
  tubular::cli::CommandProgress progress(style, out, err, "VirtualDissection",
                                         "Unfolding " + cli.text("inputModel"));
  progress.observe(logic, [&logic]() { return std::string(logic->GetProgressText()); });

  vtkNew<vtkTubularScene> scene;
  vtkNew<vtkTubularModelNode> input, flat, centrelineModel;
  vtkNew<vtkTubularMarkupsNode> centreline;
  input->SetName(cli.text("inputModel").c_str());
  centreline->SetName("Centreline");
  scene->AddNode(input);
  scene->AddNode(flat);
  scene->AddNode(centreline);
  scene->AddNode(centrelineModel);
  try
  {
    input->SetAndObservePolyData(tubular::readSurface(cli.text("inputModel")));
  }
  catch (const tubular::Error& error)
  {
    err << "VirtualDissection: input " << error.what() << std::endl;
    return 1;
  }
  const int width = cli.integer("imageWidth"), height = cli.integer("imageHeight");
  bool ok = logic->Unfold(input, parameters, flat, centreline, centrelineModel);
  std::vector<std::pair<std::string, std::string>> results;
  bool queried = false;
  if (ok && cli.has("queryPoint") && !cli.points("queryPoint").empty())
  {
    const auto lps = cli.points("queryPoint").front();
    const double ras[3] = {-lps[0], -lps[1], lps[2]};
    ok = logic->QueryPoint(flat, centreline, width, height, ras);
    if (ok)
    {
      int found[2];
      logic->GetPixel(found);
      results.push_back({"pointPixel", std::to_string(found[0]) + "," + std::to_string(found[1])});
      queried = true;
    }
  }
  if (ok && pixel.size() == 2)
  {
    ok = logic->QueryPixel(flat, centreline, width, height, static_cast<int>(pixel[0]),
                           static_cast<int>(pixel[1]));
    queried = ok;
  }
  if (ok && queried)
  {
    double value[3];
    logic->GetSurfacePoint(value);
    results.push_back({"surfacePointRAS", triple(value)});
    logic->GetCentrelinePoint(value);
    results.push_back({"centerlinePointRAS", triple(value)});
    logic->GetCameraPosition(value);
    results.push_back({"cameraPositionRAS", triple(value)});
    logic->GetCameraFocalPoint(value);
    results.push_back({"cameraFocalPointRAS", triple(value)});
    logic->GetCameraViewUp(value);
    results.push_back({"cameraViewUpRAS", triple(value)});
    results.push_back({"cameraFallback", logic->GetCameraFallback() ? "true" : "false"});
  }
  try
  {
    if (ok)
    {
      tubular::writeSurface(flat->GetPolyData(), cli.text("flatModel"));
      if (cli.has("centerline"))
      {
        tubular::writeMarkups(centreline, cli.text("centerline"));
      }
      if (cli.has("centerlineModel"))
      {
        tubular::writeSurface(centrelineModel->GetPolyData(), cli.text("centerlineModel"));
      }
    }
    if (ok && cli.has("flatImage"))
    {
      ok = logic->RenderFlatView(flat, width, height, cli.text("overlay").c_str(),
                                 cli.text("flatImage").c_str());
    }
    if (ok && cli.has("cameraImage"))
    {
      if (!queried)
      {
        err << "VirtualDissection: --cameraImage needs --query-pixel or --query-point" << std::endl;
        return 2;
      }
      ok = logic->RenderCameraView(flat, 640, 480, cli.text("cameraImage").c_str());
    }
  }
  catch (const tubular::Error& error)
  {
    err << "VirtualDissection: output " << error.what() << std::endl;
    return 1;
  }
  progress.finish();
  if (!ok)
  {
    err << logic->GetErrorMessage() << std::endl;
    return 1;
  }
  results.insert(results.begin(), {"cylinderLength", std::to_string(logic->GetCylinderLength())});
  if (style == tubular::cli::OutputStyle::Shell)
  {
    out << logic->GetReport();
    for (const auto& [name, value] : results)
    {
      out << name << " = " << value << "\n";
    }
  }
  try
  {
    cli.writeReturnParameters(results);
  }
  catch (const std::exception& error)
  {
    err << "VirtualDissection: " << error.what() << std::endl;
    return 1;
  }
  return 0;
}
