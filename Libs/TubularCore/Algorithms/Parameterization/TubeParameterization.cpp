#include "Parameterization/TubeParameterization.h"

#include "Core/Errors.h"
#include "Parameterization/HakerCylindrical.h"

#include <unordered_map>

namespace tubular
{

std::string methodName(ParameterizationMethod method)
{
  switch (method)
  {
  case ParameterizationMethod::Conformal:
    return "conformal";
  case ParameterizationMethod::Haker:
    return "haker";
  case ParameterizationMethod::Stretch:
    return "stretch";
  }
  return "unknown";
}

std::vector<std::string> methodNames()
{
  return {methodName(ParameterizationMethod::Conformal), methodName(ParameterizationMethod::Haker),
          methodName(ParameterizationMethod::Stretch)};
}

ParameterizationMethod methodFromName(const std::string& name)
{
  for (auto method : {ParameterizationMethod::Conformal, ParameterizationMethod::Haker,
                      ParameterizationMethod::Stretch})
  {
    if (methodName(method) == name)
    {
      return method;
    }
  }
  std::string valid;
  for (const auto& candidate : methodNames())
  {
    valid += (valid.empty() ? "" : ", ") + candidate;
  }
  throw InvalidInputError("unknown parameterization method '" + name + "' (choose " + valid + ")");
}

namespace
{

// Input vertex id -> prepared-tube vertex id.
int preparedVertex(const std::unordered_map<int, int>& fromInput, int inputVertex, const char* what)
{
  const auto found = fromInput.find(inputVertex);
  if (found == fromInput.end())
  {
    throw InvalidInputError(std::string(what) + " vertex " + std::to_string(inputVertex) +
                            " is not part of the prepared tube (removed or out of range)");
  }
  return found->second;
}

} // namespace

TubeParameterization parameterizeTube(const TriangleMesh& input,
                                      const TubeParameterizationOptions& options)
{
  const ProgressRange progress(options.progress, 0.0, 1.0);
  progress.report(0.0, "checking the tube");
  TubeParameterization result;
  result.tube = prepareTube(input, options.preparation);

  // Input vertex ids -> prepared ones, for the pins and the seam (only when they are given).
  std::unordered_map<int, int> fromInput;
  if (!options.pins.empty() || options.seamStartVertex >= 0)
  {
    for (size_t v = 0; v < result.tube.inputVertex.size(); ++v)
    {
      fromInput[result.tube.inputVertex[v]] = static_cast<int>(v);
    }
  }
  if (options.method != ParameterizationMethod::Conformal &&
      (!options.pins.empty() || options.seamStartVertex >= 0))
  {
    throw InvalidInputError("pins and seam choices are offered by the conformal method only");
  }

  const ProgressCallback methodProgress = progress.subrange(0.1, 0.9);
  switch (options.method)
  {
  case ParameterizationMethod::Conformal:
  {
    ConformalOptions conformal;
    conformal.progress = methodProgress;
    for (ParameterPin pin : options.pins)
    {
      pin.vertex = preparedVertex(fromInput, pin.vertex, "pinned");
      conformal.pins.push_back(pin);
    }
    if (options.seamStartVertex >= 0)
    {
      conformal.seamStartVertex = preparedVertex(fromInput, options.seamStartVertex, "seam start");
    }
    result.map = conformalCylindricalMap(result.tube.mesh, result.tube.ends, conformal);
    break;
  }
  case ParameterizationMethod::Haker:
  {
    HakerOptions haker;
    haker.progress = methodProgress;
    result.map = hakerCylindricalMap(result.tube.mesh, result.tube.ends, haker);
    break;
  }
  case ParameterizationMethod::Stretch:
  {
    StretchOptions stretch = options.stretch;
    stretch.progress = methodProgress;
    result.map = stretchCylindricalMap(result.tube.mesh, result.tube.ends, stretch,
                                       &result.stretchStatistics);
    break;
  }
  }
  progress.report(0.9, "measuring the distortion");
  result.distortion = measureDistortion(result.tube.mesh, result.map);
  const auto& flipped = result.distortion.flippedFaces;
  if (!flipped.empty() && !options.allowFlippedTriangles)
  {
    std::string ids;
    for (size_t i = 0; i < flipped.size() && i < 5; ++i)
    {
      ids += (i ? ", " : "") + std::to_string(flipped[i]);
    }
    throw SolverError("the " + result.map.method + " map reverses " +
                      std::to_string(flipped.size()) + " triangle" +
                      (flipped.size() == 1 ? "" : "s") + " (" + ids +
                      (flipped.size() > 5 ? ", ..." : "") +
                      "), so it is not one-to-one there; try another method, or allow flipped "
                      "triangles to keep the map as it is");
  }
  progress.report(1.0, "done");
  return result;
}

} // namespace tubular
