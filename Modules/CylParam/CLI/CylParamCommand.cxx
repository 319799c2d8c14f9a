#include "CylParamCommand.h"

#include "CLI/CliModule.h"
#include "CylParamXml.h"
#include "Scene/vtkTubularParameterNode.h"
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

} // namespace

int runCylParamCommand(int argc, const char* const* argv, tubular::cli::OutputStyle style,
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

  tubular::cli::CommandProgress progress(style, out, err, "CylParam",
                                         "Parameterizing " + cli.text("inputModel"));
  progress.observe(logic, [&logic]() { return std::string(logic->GetProgressText()); });

  const bool ok =
      logic->ParameterizeFile(cli.text("inputModel"), parameters, cli.text("outputModel"),
                              cli.has("displayModel") ? cli.text("displayModel") : "");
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
