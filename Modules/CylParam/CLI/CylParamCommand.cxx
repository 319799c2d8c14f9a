#include "CylParamCommand.h"

#include "CLI/CliModule.h"
#include "CylParamXml.h"
#include "Scene/vtkTubularParameterNode.h"
#include "vtkCylParamLogic.h"

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkNew.h>

#include <cmath>
#include <iomanip>
#include <memory>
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

struct ProgressListener
{
  CylParamOutputStyle style;
  std::ostream& err;
  std::unique_ptr<tubular::cli::SlicerProgress> slicer;
  std::string lastStage;
};

} // namespace

int runCylParamCommand(int argc, const char* const* argv, CylParamOutputStyle style,
                       std::ostream& out, std::ostream& err)
{
  tubular::cli::CliModule cli(kCylParamXml);
  int exitCode = 0;
  if (!cli.parse(argc, argv, out, err, exitCode))
  {
    return exitCode;
  }
  vtkNew<vtkCylParamLogic> logic;
  vtkNew<vtkTubularParameterNode> parameters;
  logic->SetDefaultParameters(parameters);
  const std::string problem = fillParameters(cli, parameters);
  if (!problem.empty())
  {
    err << (argc > 0 ? argv[0] : "CylParam") << ": " << problem << "\n";
    return 2;
  }

  ProgressListener listener{style, err, nullptr, ""};
  if (style == CylParamOutputStyle::Slicer)
  {
    listener.slicer = std::make_unique<tubular::cli::SlicerProgress>(
        out, "CylParam", "Parameterizing " + cli.text("inputModel"));
  }
  vtkNew<vtkCallbackCommand> onProgress;
  onProgress->SetClientData(&listener);
  onProgress->SetCallback(
      [](vtkObject* caller, unsigned long, void* client, void* data)
      {
        auto* l = static_cast<ProgressListener*>(client);
        auto* logic = static_cast<vtkCylParamLogic*>(caller);
        const double fraction = *static_cast<double*>(data);
        if (l->slicer)
        {
          l->slicer->report(fraction, logic->GetProgressText());
        }
        else if (logic->GetProgressText() != l->lastStage)
        {
          l->lastStage = logic->GetProgressText();
          l->err << "[" << std::setw(3) << static_cast<int>(std::round(100.0 * fraction)) << "%] "
                 << l->lastStage << std::endl;
        }
      });
  logic->AddObserver(vtkCommand::ProgressEvent, onProgress);

  const bool ok =
      logic->ParameterizeFile(cli.text("inputModel"), parameters, cli.text("outputModel"),
                              cli.has("displayModel") ? cli.text("displayModel") : "");
  if (listener.slicer)
  {
    listener.slicer->finish();
  }
  if (!ok)
  {
    err << logic->GetErrorMessage() << std::endl;
    return 1;
  }
  if (style == CylParamOutputStyle::Shell)
  {
    out << logic->GetReport();
  }
  try
  {
    cli.writeReturnParameters(
        {{"cylinderLength", number(logic->GetCylinderLength())},
         {"distortionDirichlet", number(logic->GetDistortionDirichlet())},
         {"distortionStretch", number(logic->GetDistortionStretch())},
         {"distortionArea", number(logic->GetDistortionArea())},
         {"distortionAngle", number(logic->GetDistortionAngle())},
         {"flippedTriangles", std::to_string(logic->GetNumberOfFlippedTriangles())},
         {"flippedEars", std::to_string(logic->GetNumberOfFlippedEars())}});
  }
  catch (const std::exception& error)
  {
    err << "CylParam: " << error.what() << std::endl;
    return 1;
  }
  return 0;
}
