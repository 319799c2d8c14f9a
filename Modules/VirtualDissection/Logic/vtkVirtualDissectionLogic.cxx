#include "vtkVirtualDissectionLogic.h"

#include "Core/Cancel.h"
#include "Core/Errors.h"
#include "IO/MeshConversion.h"
#include "Mesh/MeshGeometry.h"
#include "Parameterization/Distortion.h"
#include "Parameterization/TubeParameterization.h"
#include "Rendering/DissectionRenderer.h"
#include "Scene/ArrayNames.h"
#include "Scene/FlatModel.h"
#include "Scene/ParameterValues.h"
#include "Scene/ParameterizedModel.h"
#include "Scene/vtkTubularMarkupsNode.h"
#include "Scene/vtkTubularModelNode.h"
#include "Scene/vtkTubularParameterNode.h"
#include "Segmentation/SurfaceRepair.h"
#include "Unfolding/Centreline.h"
#include "Unfolding/FlatMesh.h"
#include "Unfolding/FlatNavigation.h"
#include "Unfolding/ShadingNormals.h"

#include <vtkCellArray.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkTriangleFilter.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

vtkStandardNewMacro(vtkVirtualDissectionLogic);

struct vtkVirtualDissectionLogic::Navigation
{
  vtkTubularModelNode* flatNode = nullptr;
  vtkTubularMarkupsNode* centrelineNode = nullptr;
  vtkMTimeType flatTime = 0, centrelineTime = 0;
  tubular::FlatMesh flat;
  Eigen::MatrixX3d normals;
  double scale = 1.0;
  tubular::Centreline centreline;
  std::unique_ptr<tubular::FlatNavigator> navigator;
};

struct vtkVirtualDissectionLogic::QueryResult
{
  bool valid = false;
  tubular::SurfaceHit hit;
  Eigen::Vector3d centrelinePoint = Eigen::Vector3d::Zero();
  tubular::CameraPose camera;
  Eigen::Vector2i pixel = Eigen::Vector2i::Zero();
};

namespace
{

using tubular::parseBoolean;

tubular::Centreline centrelineFromNode(vtkTubularMarkupsNode* node, double length)
{
  tubular::Centreline line;
  const int n = node->GetNumberOfControlPoints();
  line.points.resize(n, 3);
  for (int i = 0; i < n; ++i)
  {
    double p[3];
    node->GetNthControlPointPosition(i, p);
    line.points.row(i) << p[0], p[1], p[2];
    line.axial.push_back(n > 1 ? length * i / (n - 1) : 0.0);
  }
  return line;
}

vtkSmartPointer<vtkPolyData> polyline(const tubular::Centreline& line)
{
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> lines;
  lines->InsertNextCell(static_cast<int>(line.points.rows()));
  for (Eigen::Index i = 0; i < line.points.rows(); ++i)
  {
    points->InsertNextPoint(line.points(i, 0), line.points(i, 1), line.points(i, 2));
    lines->InsertCellPoint(i);
  }
  auto polyData = vtkSmartPointer<vtkPolyData>::New();
  polyData->SetPoints(points);
  polyData->SetLines(lines);
  return polyData;
}

void copy(const Eigen::Vector3d& from, double to[3])
{
  for (int k = 0; k < 3; ++k)
  {
    to[k] = from[k];
  }
}

} // namespace

vtkVirtualDissectionLogic::vtkVirtualDissectionLogic() : Query(std::make_unique<QueryResult>()) {}

vtkVirtualDissectionLogic::~vtkVirtualDissectionLogic() = default;

const char* vtkVirtualDissectionLogic::GetParameterNames()
{
  static const std::string names = []
  {
    std::string joined;
    for (const char* name :
         {MethodParameter, MillimetresParameter, RepairParameter, RepairVoxelSizeParameter,
          OpenEndsParameter, OpeningPointsParameter, OpeningRadiusParameter, SegmentParameter})
    {
      joined += (joined.empty() ? "" : ",") + std::string(name);
    }
    return joined;
  }();
  return names.c_str();
}

void vtkVirtualDissectionLogic::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "CylinderLength: " << this->CylinderLength << "\n";
}

void vtkVirtualDissectionLogic::SetDefaultParameters(vtkTubularParameterNode* parameters)
{
  if (!parameters)
  {
    return;
  }
  parameters->SetModuleName("VirtualDissection");
  if (!parameters->HasParameter(MethodParameter))
  {
    parameters->SetParameter(MethodParameter, DefaultMethod);
  }
  if (!parameters->HasParameter(MillimetresParameter))
  {
    parameters->SetParameter(MillimetresParameter, "false");
  }
  if (!parameters->HasParameter(RepairParameter))
  {
    parameters->SetParameter(RepairParameter, "true");
  }
  if (!parameters->HasParameter(SegmentParameter))
  {
    parameters->SetParameter(SegmentParameter, "0");
  }
  if (!parameters->HasParameter(RepairVoxelSizeParameter))
  {
    parameters->SetParameter(RepairVoxelSizeParameter, "0");
  }
}

void vtkVirtualDissectionLogic::SetProgress(double fraction, const std::string& text)
{
  this->ProgressText = text;
  this->InvokeEvent(vtkCommand::ProgressEvent, &fraction);
  if (this->CancelRequested.exchange(false))
  {
    throw tubular::CancelledError("the run was cancelled");
  }
}

bool vtkVirtualDissectionLogic::Fail(const std::string& message)
{
  this->ErrorMessage = "VirtualDissection: " + message;
  return false;
}

bool vtkVirtualDissectionLogic::Unfold(vtkTubularModelNode* input,
                                       vtkTubularParameterNode* parameters,
                                       vtkTubularModelNode* flatNode,
                                       vtkTubularMarkupsNode* centrelineNode,
                                       vtkTubularModelNode* centrelineModel)
{
  const tubular::ClearOnExit clearCancel(this->CancelRequested);
  this->ErrorMessage.clear();
  if (!input || !input->GetPolyData())
  {
    return this->Fail("no input model");
  }
  if (!flatNode || !centrelineNode)
  {
    return this->Fail("no output nodes for the flat model and the centreline");
  }
  const std::string name = std::string("input '") + input->GetName() + "': ";
  try
  {
    vtkNew<vtkTriangleFilter> triangles;
    triangles->SetInputData(tubular::chosenSegment(
        input->GetPolyData(), parameters ? parameters->GetParameter(SegmentParameter) : nullptr));
    triangles->PassLinesOff();
    triangles->PassVertsOff();
    triangles->Update();
    vtkSmartPointer<vtkPolyData> parameterized = triangles->GetOutput();

    tubular::TriangleMesh mesh;
    tubular::CylindricalMap map;
    tubular::SurfaceRepairReport repairReport;
    std::string problem;
    if (!tubular::readParameterizedModel(parameterized, mesh, map, problem))
    {
      const char* method = parameters ? parameters->GetParameter(MethodParameter) : nullptr;
      const std::string chosen = method && *method ? method : DefaultMethod;
      if (chosen == "none")
      {
        return this->Fail(name + problem + ", and no parameterization method was chosen");
      }
      tubular::TubeParameterizationOptions options;
      options.method = tubular::methodFromName(chosen);
      const auto get = [parameters](const char* key) -> const char*
      { return parameters ? parameters->GetParameter(key) : nullptr; };
      options.preparation.openClosedSurface = parseBoolean(get(OpenEndsParameter));
      const auto radius = tubular::parseNumbers(get(OpeningRadiusParameter), "OpeningRadius", 1);
      if (!radius.empty())
      {
        options.preparation.opening.radius = radius[0];
      }
      const auto points = tubular::parseNumbers(get(OpeningPointsParameter), "OpeningPoints", 6);
      if (!points.empty())
      {
        options.preparation.opening.centres =
            std::array<Eigen::Vector3d, 2>{Eigen::Vector3d(points[0], points[1], points[2]),
                                           Eigen::Vector3d(points[3], points[4], points[5])};
      }
      options.progress = [this](double fraction, const std::string& stage)
      {
        // The repair is a stage of its own in the command's times.
        this->SetProgress(0.8 * fraction,
                          stage.rfind("repair", 0) == 0 ? stage : "parameterizing: " + stage);
      };
      const tubular::TubeRepairOptions repair = tubular::tubeRepairOptions(
          parameters ? parameters->GetParameter(RepairParameter) : nullptr,
          parameters ? parameters->GetParameter(RepairVoxelSizeParameter) : nullptr);
      const tubular::TubeParameterization result = tubular::parameterizeRepairedTube(
          tubular::toTriangleMesh(parameterized), options, repair, repairReport);
      parameterized = tubular::parameterizedPolyData(result, parameterized);
      tubular::recordRepair(parameterized, repairReport);
      mesh = result.tube.mesh;
      map = result.map;
    }
    this->SetProgress(0.8, "cutting and flattening");
    const tubular::FlatMesh flat = tubular::unfoldToRectangle(mesh, map);
    this->SetProgress(0.9, "centreline and shading");
    const tubular::Centreline centreline = tubular::computeCentreline(mesh, map);
    const Eigen::MatrixX3d surfaceNormals =
        tubular::flatSurfaceNormals(flat, tubular::vertexNormals(mesh));
    const Eigen::MatrixX3d shading =
        tubular::centrelineViewNormals(flat, surfaceNormals, centreline);
    const bool millimetres =
        parameters && parseBoolean(parameters->GetParameter(MillimetresParameter));
    const double scale = millimetres ? tubular::millimetreScale(mesh, map) : 1.0;

    flatNode->SetAndObservePolyData(
        tubular::flatPolyData(flat, shading, surfaceNormals, parameterized, scale));
    flatNode->SetAttribute("VirtualDissection.Method", map.method.c_str());
    if (flatNode->GetScene() && input->GetScene())
    {
      flatNode->SetNodeReferenceID("VirtualDissection.Input", input->GetID());
      flatNode->SetNodeReferenceID("VirtualDissection.Centreline", centrelineNode->GetID());
    }
    centrelineNode->SetMarkupType("Curve");
    centrelineNode->RemoveAllControlPoints();
    for (Eigen::Index i = 0; i < centreline.points.rows(); ++i)
    {
      centrelineNode->AddControlPoint(centreline.points(i, 0), centreline.points(i, 1),
                                      centreline.points(i, 2));
    }
    if (centrelineModel)
    {
      centrelineModel->SetAndObservePolyData(polyline(centreline));
    }
    this->CylinderLength = map.length;
    // Where the map cannot be read to scale (a caecal pouch, a sharp flexure): the area
    // distortion (gamma Gamma + 1 / gamma Gamma) / 2 above 2, an area changed more than 3.7
    // times. The summary's area-weighted mean hides it (1.14 for a whole ascending colon whose
    // pouch reaches 5.8).
    {
      const tubular::DistortionReport distortion = tubular::measureDistortion(mesh, map);
      const Eigen::VectorXd areas = tubular::faceAreas(mesh);
      double total = 0.0, high = 0.0, worst = 1.0;
      double from = std::numeric_limits<double>::infinity(), to = -from;
      for (int f = 0; f < mesh.faceCount(); ++f)
      {
        const double d = distortion.area(f);
        if (!std::isfinite(d))
        {
          continue;
        }
        total += areas(f);
        if (d > 2.0)
        {
          high += areas(f);
          worst = std::max(worst, d);
          for (int k = 0; k < 3; ++k)
          {
            from = std::min(from, map.uv(mesh.F(f, k), 1));
            to = std::max(to, map.uv(mesh.F(f, k), 1));
          }
        }
      }
      this->HighDistortionFraction = total > 0.0 ? high / total : 0.0;
      this->DistortionWarning.clear();
      if (this->HighDistortionFraction >= 0.01)
      {
        std::ostringstream warning;
        warning << std::fixed << std::setprecision(1) << "the map changes areas more than 3.7 times"
                << " over " << 100.0 * this->HighDistortionFraction
                << " % of the wall (area distortion up to " << worst << ", between "
                << std::setprecision(0) << 100.0 * from / map.length << " and "
                << 100.0 * to / map.length
                << " % of the length from the first end): shapes there are not to scale; the "
                   "overlay DistortionArea shows where";
        this->DistortionWarning = warning.str();
      }
    }
    this->Repaired = repairReport.repaired;
    this->RepairDefect = repairReport.repaired ? repairReport.defectAndPlace() : "";
    this->RepairSummary = repairReport.repaired ? repairReport.summary() : "";
    this->RepairMeanDistance = repairReport.meanDistance;
    this->RepairMaxDistance = repairReport.maxDistance;
    std::ostringstream report;
    if (this->Repaired)
    {
      report << "Surface " << this->RepairSummary << "\n";
    }
    for (const std::string& warning : repairReport.warnings)
    {
      report << "Warning: " << warning << "\n";
    }
    if (!this->DistortionWarning.empty())
    {
      report << "Warning: " << this->DistortionWarning << "\n";
    }
    report << "Method: " << map.method << ", cylinder length h = " << map.length << "\n"
           << "Flat view: " << flat.plane.vertexCount() << " vertices, " << flat.plane.faceCount()
           << " triangles on a 2 pi x h rectangle" << (millimetres ? " (in millimetres)" : "")
           << "\n"
           << "Centreline: " << centreline.points.rows() << " points\n";
    this->Report = report.str();
    this->SetProgress(1.0, "done");
    return true;
  }
  catch (const tubular::CancelledError&)
  {
    return this->Fail("the run was cancelled; nothing was changed");
  }
  catch (const tubular::Error& error)
  {
    std::string message = name + error.what();
    if (message.find("closed surface without boundary") != std::string::npos &&
        !(parameters && parseBoolean(parameters->GetParameter(OpenEndsParameter))))
    {
      message += " (set OpenEnds: --openEnds, with --openingPoint at each end)";
    }
    return this->Fail(message);
  }
}

bool vtkVirtualDissectionLogic::RenderFlatView(vtkTubularModelNode* flat, int width, int height,
                                               const char* overlay, const char* path)
{
  this->ErrorMessage.clear();
  if (!flat || !flat->GetPolyData() || !path)
  {
    return this->Fail("no flat model or no file to render to");
  }
  try
  {
    tubular::FlatPanel panel;
    panel.flat = flat->GetPolyData();
    panel.overlay = overlay ? overlay : "";
    if (panel.overlay == tubular::arrays::DistortionArea ||
        panel.overlay == tubular::arrays::DistortionAngle)
    {
      panel.range = {1.0, 3.0};
      panel.logScale = true;
    }
    double length = this->CylinderLength;
    vtkDataArray* stored =
        flat->GetPolyData()->GetFieldData()->GetArray(tubular::arrays::CylinderLength);
    if (stored)
    {
      length = stored->GetComponent(0, 0);
    }
    const tubular::FlatImageLayout layout = tubular::layoutFlatImage(length, width, height);
    tubular::renderFlatViews({panel}, layout.width, layout.height, path);
    return true;
  }
  catch (const tubular::Error& error)
  {
    return this->Fail(std::string("flat view '") + path + "': " + error.what());
  }
}

const vtkVirtualDissectionLogic::Navigation*
vtkVirtualDissectionLogic::NavigationFor(vtkTubularModelNode* flatNode,
                                         vtkTubularMarkupsNode* centrelineNode)
{
  if (this->Cache && this->Cache->flatNode == flatNode &&
      this->Cache->centrelineNode == centrelineNode &&
      this->Cache->flatTime == flatNode->GetMTime() &&
      this->Cache->centrelineTime == centrelineNode->GetMTime())
  {
    return this->Cache.get();
  }
  // A flat model knows the centreline it was unfolded with: another one would navigate to the
  // wrong places without a word.
  const char* own = flatNode->GetNodeReferenceID("VirtualDissection.Centreline");
  if (own && *own && centrelineNode->GetID() && *centrelineNode->GetID() &&
      std::string(own) != centrelineNode->GetID())
  {
    throw tubular::InvalidInputError(std::string("centreline '") + centrelineNode->GetName() +
                                     "' is not the one flat model '" + flatNode->GetName() +
                                     "' was unfolded with (" + own + ")");
  }
  auto navigation = std::make_unique<Navigation>();
  std::string problem;
  if (!tubular::readFlatModel(flatNode->GetPolyData(), navigation->flat, navigation->normals,
                              navigation->scale, problem))
  {
    throw tubular::InvalidInputError(std::string("flat model '") + flatNode->GetName() +
                                     "': " + problem);
  }
  if (centrelineNode->GetNumberOfControlPoints() < 2)
  {
    throw tubular::InvalidInputError(std::string("centreline '") + centrelineNode->GetName() +
                                     "' has fewer than two points");
  }
  navigation->centreline = centrelineFromNode(centrelineNode, navigation->flat.length);
  navigation->navigator = std::make_unique<tubular::FlatNavigator>(
      navigation->flat, navigation->centreline, navigation->normals);
  navigation->flatNode = flatNode;
  navigation->centrelineNode = centrelineNode;
  navigation->flatTime = flatNode->GetMTime();
  navigation->centrelineTime = centrelineNode->GetMTime();
  this->Cache = std::move(navigation);
  return this->Cache.get();
}

namespace
{
// The answer of a query: the surface point, its centreline point, the camera looking at it.
template <class Result, class Navigation>
void answer(Result& query, const Navigation& navigation, const tubular::SurfaceHit& hit, int x,
            int y)
{
  query.hit = hit;
  query.centrelinePoint = navigation.centreline.at(hit.parameter.y());
  query.camera = navigation.navigator->cameraFor(hit);
  query.pixel = {x, y};
  query.valid = true;
}
} // namespace

bool vtkVirtualDissectionLogic::QueryPixel(vtkTubularModelNode* flat,
                                           vtkTubularMarkupsNode* centreline, int width, int height,
                                           int x, int y)
{
  this->ErrorMessage.clear();
  this->Query->valid = false;
  if (!flat || !flat->GetPolyData() || !centreline)
  {
    return this->Fail("no flat model or centreline to navigate");
  }
  try
  {
    const Navigation* navigation = this->NavigationFor(flat, centreline);
    const tubular::FlatImageLayout layout =
        tubular::layoutFlatImage(navigation->flat.length, width, height);
    if (x < 0 || y < 0 || x >= layout.width || y >= layout.height)
    {
      return this->Fail("pixel " + std::to_string(x) + "," + std::to_string(y) +
                        " lies outside the " + std::to_string(layout.width) + " x " +
                        std::to_string(layout.height) + " flat view");
    }
    const auto hit = navigation->navigator->hitAtParameter(layout.parameterOfPixel(x, y));
    if (!hit)
    {
      return this->Fail("pixel " + std::to_string(x) + "," + std::to_string(y) +
                        " shows no surface (it lies in the margin of the flat view)");
    }
    answer(*this->Query, *navigation, *hit, x, y);
    return true;
  }
  catch (const tubular::Error& error)
  {
    return this->Fail(error.what());
  }
}

bool vtkVirtualDissectionLogic::QueryParameter(vtkTubularModelNode* flat,
                                               vtkTubularMarkupsNode* centreline, double angle,
                                               double axial)
{
  this->ErrorMessage.clear();
  this->Query->valid = false;
  if (!flat || !flat->GetPolyData() || !centreline)
  {
    return this->Fail("no flat model or centreline to navigate");
  }
  try
  {
    const Navigation* navigation = this->NavigationFor(flat, centreline);
    const auto hit = navigation->navigator->hitAtParameter(Eigen::Vector2d(angle, axial));
    if (!hit)
    {
      return this->Fail("the flat point (" + std::to_string(angle) + ", " + std::to_string(axial) +
                        ") lies outside the unfolded surface");
    }
    answer(*this->Query, *navigation, *hit, -1, -1);
    return true;
  }
  catch (const tubular::Error& error)
  {
    return this->Fail(error.what());
  }
}

double vtkVirtualDissectionLogic::GetFlatScale(vtkTubularModelNode* flat)
{
  this->ErrorMessage.clear();
  if (!flat || !flat->GetPolyData())
  {
    this->Fail("no flat model");
    return 0.0;
  }
  vtkDataArray* scale = flat->GetPolyData()->GetFieldData()->GetArray(tubular::arrays::FlatScale);
  return scale && scale->GetNumberOfTuples() > 0 ? scale->GetTuple1(0) : 1.0;
}

bool vtkVirtualDissectionLogic::QueryPoint(vtkTubularModelNode* flat,
                                           vtkTubularMarkupsNode* centreline, int width, int height,
                                           const double point[3])
{
  this->ErrorMessage.clear();
  this->Query->valid = false;
  if (!flat || !flat->GetPolyData() || !centreline)
  {
    return this->Fail("no flat model or centreline to navigate");
  }
  try
  {
    const Navigation* navigation = this->NavigationFor(flat, centreline);
    const tubular::FlatImageLayout layout =
        tubular::layoutFlatImage(navigation->flat.length, width, height);
    const Eigen::Vector2d parameter =
        navigation->navigator->parameterOfPoint(Eigen::Vector3d(point[0], point[1], point[2]));
    const Eigen::Vector2i pixel = layout.pixelOfParameter(parameter.x(), parameter.y());
    const int x = std::clamp(pixel.x(), 0, layout.width - 1);
    const int y = std::clamp(pixel.y(), 0, layout.height - 1);
    const auto hit = navigation->navigator->hitAtParameter(parameter);
    if (!hit)
    {
      return this->Fail("the point has no place in the flat view");
    }
    // A point farther from the surface than the surface is large is no point of this colon
    // (another scan's, or a coordinate typed in the wrong units): refused, not snapped.
    const tubular::Vertices& surface = navigation->flat.surface;
    const double size =
        surface.rows() ? (surface.colwise().maxCoeff() - surface.colwise().minCoeff()).norm() : 0.0;
    const Eigen::Vector3d asked(point[0], point[1], point[2]);
    const double distance = (asked - hit->point).norm();
    if (!std::isfinite(distance) || distance > size)
    {
      std::ostringstream text;
      text << std::fixed << std::setprecision(1) << "the point (" << point[0] << ", " << point[1]
           << ", " << point[2] << ") RAS lies " << distance
           << " mm from the surface, farther than the surface's size (" << size
           << " mm): it is not a point of this model";
      return this->Fail(text.str());
    }
    answer(*this->Query, *navigation, *hit, x, y);
    return true;
  }
  catch (const tubular::Error& error)
  {
    return this->Fail(error.what());
  }
}

bool vtkVirtualDissectionLogic::RenderCameraView(vtkTubularModelNode* flat, int width, int height,
                                                 const char* path)
{
  this->ErrorMessage.clear();
  if (!this->Query->valid || !this->Cache || this->Cache->flatNode != flat || !path)
  {
    return this->Fail("no query on this flat model to render a camera view for");
  }
  try
  {
    tubular::TriangleMesh surface;
    surface.V = this->Cache->flat.surface;
    surface.F = this->Cache->flat.plane.F;
    tubular::renderCameraView(tubular::toPolyData(surface), this->Query->camera, width, height,
                              path);
    return true;
  }
  catch (const tubular::Error& error)
  {
    return this->Fail(std::string("camera view '") + path + "': " + error.what());
  }
}

void vtkVirtualDissectionLogic::GetSurfacePoint(double point[3]) const
{
  copy(this->Query->hit.point, point);
}
void vtkVirtualDissectionLogic::GetCentrelinePoint(double point[3]) const
{
  copy(this->Query->centrelinePoint, point);
}
void vtkVirtualDissectionLogic::GetCameraPosition(double point[3]) const
{
  copy(this->Query->camera.position, point);
}
void vtkVirtualDissectionLogic::GetCameraFocalPoint(double point[3]) const
{
  copy(this->Query->camera.focalPoint, point);
}
void vtkVirtualDissectionLogic::GetCameraViewUp(double direction[3]) const
{
  copy(this->Query->camera.viewUp, direction);
}
bool vtkVirtualDissectionLogic::GetCameraFallback() const
{
  return this->Query->camera.fallback;
}
void vtkVirtualDissectionLogic::GetParameter(double parameter[2]) const
{
  parameter[0] = this->Query->hit.parameter.x();
  parameter[1] = this->Query->hit.parameter.y();
}

void vtkVirtualDissectionLogic::GetPixel(int pixel[2]) const
{
  pixel[0] = this->Query->pixel.x();
  pixel[1] = this->Query->pixel.y();
}
