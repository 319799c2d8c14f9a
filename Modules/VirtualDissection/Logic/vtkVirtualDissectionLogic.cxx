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

#include <Eigen/Geometry>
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
  std::unique_ptr<tubular::FlatNavigator> navigator;
  /// Faces around each flat vertex, for the local scale.
  std::vector<std::vector<int>> vertexFaces;
  /// Per flat vertex: seen by an endoluminal camera so far (coverage).
  std::vector<char> seen;
  double coverage = 0.0;
};

struct vtkVirtualDissectionLogic::QueryResult
{
  bool valid = false;
  tubular::SurfaceHit hit;
  Eigen::Vector3d centrelinePoint = Eigen::Vector3d::Zero();
  tubular::CameraPose camera;
  Eigen::Vector2i pixel = Eigen::Vector2i::Zero();
  double localScale = 0.0;
};

namespace
{

using tubular::parseBoolean;

// Control points first to first + count - 1 (count < 0: to the last) of the node, sampled
// evenly in the axial coordinate from 0 to `length`.
tubular::Centreline centrelineFromNode(vtkTubularMarkupsNode* node, double length, int first = 0,
                                       int count = -1)
{
  tubular::Centreline line;
  const int n = count < 0 ? node->GetNumberOfControlPoints() - first : count;
  line.points.resize(n, 3);
  for (int i = 0; i < n; ++i)
  {
    double p[3];
    node->GetNthControlPointPosition(first + i, p);
    line.points.row(i) << p[0], p[1], p[2];
    line.axial.push_back(n > 1 ? length * i / (n - 1) : 0.0);
  }
  return line;
}

// One polyline per segment's centreline.
vtkSmartPointer<vtkPolyData> polylines(const std::vector<tubular::Centreline>& centrelines)
{
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> lines;
  for (const tubular::Centreline& line : centrelines)
  {
    lines->InsertNextCell(static_cast<int>(line.points.rows()));
    for (Eigen::Index i = 0; i < line.points.rows(); ++i)
    {
      lines->InsertCellPoint(
          points->InsertNextPoint(line.points(i, 0), line.points(i, 1), line.points(i, 2)));
    }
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
          OpenEndsParameter, OpeningPointsParameter, OpeningRadiusParameter, SegmentParameter,
          StripsParameter, StripOverlapParameter})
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
  if (!parameters->HasParameter(StripsParameter))
  {
    parameters->SetParameter(StripsParameter, "1");
  }
  if (!parameters->HasParameter(StripOverlapParameter))
  {
    parameters->SetParameter(StripOverlapParameter, "15");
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

namespace
{

constexpr int kMaximumStrips = 12;

// One segment unfolded: its parameterized surface, its flat mesh and centreline, and what the
// report says of it.
struct Piece
{
  int segment = 1;
  vtkSmartPointer<vtkPolyData> parameterized;
  tubular::TriangleMesh mesh;
  tubular::CylindricalMap map;
  tubular::SurfaceRepairReport repair;
  tubular::FlatMesh flat;
  tubular::Centreline centreline;
  Eigen::MatrixX3d surfaceNormals, shading;
  double millimetres = 1.0; // mm per parameter unit
  // Where the map changes areas more than 3.7 times: area, of the wall's, the worst value, and
  // the axial range (parameter units, from the first end).
  double area = 0.0, highArea = 0.0, worst = 1.0;
  double from = std::numeric_limits<double>::infinity(), to = -from;

  double centrelineLength() const
  {
    double length = 0.0;
    for (Eigen::Index i = 1; i < centreline.points.rows(); ++i)
    {
      length += (centreline.points.row(i) - centreline.points.row(i - 1)).norm();
    }
    return length;
  }
  Eigen::Vector3d firstEnd() const { return centreline.points.row(0).transpose(); }
  Eigen::Vector3d secondEnd() const
  {
    return centreline.points.row(centreline.points.rows() - 1).transpose();
  }
  // Half a turn in the plane: the second end becomes the first.
  void turn()
  {
    tubular::turnFlatMesh(flat);
    tubular::Centreline turned;
    const Eigen::Index n = centreline.points.rows();
    turned.points = centreline.points.colwise().reverse();
    for (Eigen::Index i = n - 1; i >= 0; --i)
    {
      turned.axial.push_back(map.length - centreline.axial[static_cast<size_t>(i)]);
    }
    centreline = std::move(turned);
    const double low = map.length - to, high = map.length - from;
    from = low;
    to = high;
  }
};

// The segments' order along the colon is the surface's (TubularSegment numbers them so); each
// segment's first end is the one that faces the segment before it (the first segment's, the end
// away from the second).
void orientAlongTheColon(std::vector<Piece>& pieces)
{
  if (pieces.size() < 2)
  {
    return;
  }
  const auto nearest = [](const Eigen::Vector3d& p, const Piece& piece)
  { return std::min((p - piece.firstEnd()).norm(), (p - piece.secondEnd()).norm()); };
  if (nearest(pieces[0].firstEnd(), pieces[1]) < nearest(pieces[0].secondEnd(), pieces[1]))
  {
    pieces[0].turn();
  }
  for (size_t i = 1; i < pieces.size(); ++i)
  {
    const Eigen::Vector3d previous = pieces[i - 1].secondEnd();
    if ((previous - pieces[i].secondEnd()).norm() < (previous - pieces[i].firstEnd()).norm())
    {
      pieces[i].turn();
    }
  }
}

} // namespace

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
  const auto get = [parameters](const char* key) -> const char*
  { return parameters ? parameters->GetParameter(key) : nullptr; };
  try
  {
    // A twentieth of a turn (of the mean segment) between strips.
    const double gap = 0.05 * tubular::kTwoPi;
    const auto stripCount = tubular::parseNumbers(get(StripsParameter), "Strips", 1);
    const auto overlap = tubular::parseNumbers(get(StripOverlapParameter), "StripOverlap", 1);
    int strips = stripCount.empty() ? 1 : static_cast<int>(std::lround(stripCount[0]));
    const double overlapMm = overlap.empty() ? 15.0 : overlap[0];
    if (!stripCount.empty() && (stripCount[0] != std::round(stripCount[0]) || stripCount[0] < 0.0 ||
                                stripCount[0] > kMaximumStrips))
    {
      throw tubular::InvalidInputError("Strips must be a whole number from 0 (automatic) to " +
                                       std::to_string(kMaximumStrips) + ", not " +
                                       get(StripsParameter));
    }
    if (!(overlapMm >= 0.0))
    {
      throw tubular::InvalidInputError(std::string("StripOverlap must be 0 mm or more, not ") +
                                       get(StripOverlapParameter));
    }
    // The segments to unfold: the one asked for, or, with Segment 0, every segment of a colon
    // that collapsed in places, each in its own strip in colon order.
    std::vector<std::pair<int, vtkSmartPointer<vtkPolyData>>> surfaces;
    const std::string segmentText = get(SegmentParameter) ? get(SegmentParameter) : "";
    const int segmentCount = tubular::segmentCount(input->GetPolyData());
    if (segmentCount > 1 && (segmentText.empty() || segmentText == "0"))
    {
      if (!tubular::parseNumbers(get(OpeningPointsParameter), "OpeningPoints", 6).empty())
      {
        throw tubular::InvalidInputError(
            "the surface holds " + std::to_string(segmentCount) +
            " segments and OpeningPoints name the two ends of one: take one segment (--segment 1 "
            "to " +
            std::to_string(segmentCount) + ")");
      }
      for (int s = 1; s <= segmentCount; ++s)
      {
        surfaces.emplace_back(s, tubular::segmentOf(input->GetPolyData(), s));
      }
    }
    else
    {
      const int chosen = segmentText.empty() ? 0 : std::atoi(segmentText.c_str());
      surfaces.emplace_back(std::max(1, chosen),
                            tubular::chosenSegment(input->GetPolyData(), segmentText.c_str()));
    }

    const int count = static_cast<int>(surfaces.size());
    std::vector<Piece> pieces(surfaces.size());
    for (int i = 0; i < count; ++i)
    {
      Piece& piece = pieces[i];
      piece.segment = surfaces[i].first;
      // "parameterizing (segment 2 of 3): ...": one stage per kind in the command's times.
      const std::string which =
          count > 1 ? " (segment " + std::to_string(i + 1) + " of " + std::to_string(count) + ")"
                    : "";
      const auto stage = [&which](const std::string& text)
      {
        const size_t colon = text.find(": ");
        return colon == std::string::npos ? text + which
                                          : text.substr(0, colon) + which + text.substr(colon);
      };
      const double start = 0.9 * i / count, span = 0.9 / count;
      vtkNew<vtkTriangleFilter> triangles;
      triangles->SetInputData(surfaces[i].second);
      triangles->PassLinesOff();
      triangles->PassVertsOff();
      triangles->Update();
      piece.parameterized = triangles->GetOutput();
      std::string problem;
      if (!tubular::readParameterizedModel(piece.parameterized, piece.mesh, piece.map, problem))
      {
        const char* method = get(MethodParameter);
        const std::string chosen = method && *method ? method : DefaultMethod;
        if (chosen == "none")
        {
          throw tubular::InvalidInputError(
              (count > 1 ? "segment " + std::to_string(piece.segment) + ": " : std::string()) +
              problem + ", and no parameterization method was chosen");
        }
        tubular::TubeParameterizationOptions options;
        options.method = tubular::methodFromName(chosen);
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
        options.progress = [this, &stage, start, span](double fraction, const std::string& what)
        {
          // The repair is a stage of its own in the command's times.
          this->SetProgress(start + 0.85 * span * fraction,
                            stage(what.rfind("repair", 0) == 0 ? what : "parameterizing: " + what));
        };
        const tubular::TubeRepairOptions repair =
            tubular::tubeRepairOptions(get(RepairParameter), get(RepairVoxelSizeParameter));
        try
        {
          const tubular::TubeParameterization result = tubular::parameterizeRepairedTube(
              tubular::toTriangleMesh(piece.parameterized), options, repair, piece.repair);
          piece.parameterized = tubular::parameterizedPolyData(result, piece.parameterized);
          tubular::recordRepair(piece.parameterized, piece.repair);
          piece.mesh = result.tube.mesh;
          piece.map = result.map;
        }
        catch (const tubular::InvalidInputError& error)
        {
          if (count == 1)
          {
            throw;
          }
          throw tubular::InvalidInputError("segment " + std::to_string(piece.segment) + ": " +
                                           error.what());
        }
      }
      this->SetProgress(start + 0.85 * span, stage("cutting and flattening"));
      piece.flat = tubular::unfoldToRectangle(piece.mesh, piece.map);
      this->SetProgress(start + 0.93 * span, stage("centreline and shading"));
      piece.centreline = tubular::computeCentreline(piece.mesh, piece.map);
      piece.surfaceNormals =
          tubular::flatSurfaceNormals(piece.flat, tubular::vertexNormals(piece.mesh));
      piece.shading =
          tubular::centrelineViewNormals(piece.flat, piece.surfaceNormals, piece.centreline);
      piece.millimetres = tubular::millimetreScale(piece.mesh, piece.map);
      // Where the map cannot be read to scale (a caecal pouch, a sharp flexure): the area
      // distortion (gamma Gamma + 1 / gamma Gamma) / 2 above 2, an area changed more than 3.7
      // times. The summary's area-weighted mean hides it (1.14 for a whole ascending colon whose
      // pouch reaches 5.8).
      const tubular::DistortionReport distortion =
          tubular::measureDistortion(piece.mesh, piece.map);
      const Eigen::VectorXd areas = tubular::faceAreas(piece.mesh);
      for (int f = 0; f < piece.mesh.faceCount(); ++f)
      {
        const double d = distortion.area(f);
        if (!std::isfinite(d))
        {
          continue;
        }
        piece.area += areas(f);
        if (d > 2.0)
        {
          piece.highArea += areas(f);
          piece.worst = std::max(piece.worst, d);
          for (int k = 0; k < 3; ++k)
          {
            piece.from = std::min(piece.from, piece.map.uv(piece.mesh.F(f, k), 1));
            piece.to = std::max(piece.to, piece.map.uv(piece.mesh.F(f, k), 1));
          }
        }
      }
    }
    orientAlongTheColon(pieces);

    const bool millimetres = parseBoolean(get(MillimetresParameter));
    vtkSmartPointer<vtkPolyData> flatModel;
    std::vector<tubular::Centreline> centrelines;
    if (count == 1 && strips == 0)
    {
      // As many strips as show the wall largest in a 16:10 view.
      const Piece& piece = pieces.front();
      const double h = piece.map.length, margin = overlapMm / piece.millimetres;
      double best = 0.0;
      for (int n = 1; n <= kMaximumStrips; ++n)
      {
        const double width = n * tubular::kTwoPi + (n - 1) * gap;
        const double height = std::min(h, h / n + 2.0 * margin);
        const double pixels = std::min(16.0 / width, 10.0 / height);
        if (pixels > best * 1.0001)
        {
          best = pixels;
          strips = n;
        }
      }
    }
    if (count == 1 && strips > 1)
    {
      const Piece& piece = pieces.front();
      const double h = piece.map.length, margin = overlapMm / piece.millimetres;
      std::vector<tubular::FlatClip> parts;
      for (int k = 0; k < strips; ++k)
      {
        parts.push_back(tubular::clipFlatMesh(piece.flat, std::max(0.0, k * h / strips - margin),
                                              std::min(h, (k + 1) * h / strips + margin)));
      }
      std::vector<const tubular::FlatMesh*> flats;
      std::vector<vtkPolyData*> sources;
      Eigen::MatrixX3d shading(0, 3), normals(0, 3);
      for (const tubular::FlatClip& part : parts)
      {
        flats.push_back(&part.flat);
        sources.push_back(piece.parameterized);
        const Eigen::MatrixX3d partShading = part.carry(piece.shading, true);
        const Eigen::MatrixX3d partNormals = part.carry(piece.surfaceNormals, true);
        shading.conservativeResize(shading.rows() + partShading.rows(), 3);
        shading.bottomRows(partShading.rows()) = partShading;
        normals.conservativeResize(normals.rows() + partNormals.rows(), 3);
        normals.bottomRows(partNormals.rows()) = partNormals;
      }
      tubular::FlatMesh joined = tubular::layOutStrips(
          flats, std::vector<int>(strips, piece.segment), std::vector<double>(strips, 1.0), gap);
      for (tubular::FlatStrip& strip : joined.strips)
      {
        strip.centrelineFirst = 0;
        strip.centrelineCount = static_cast<int>(piece.centreline.points.rows());
      }
      flatModel = tubular::flatPolyData(joined, shading, normals, sources,
                                        millimetres ? piece.millimetres : 1.0);
      centrelines.push_back(piece.centreline);
    }
    else if (count == 1)
    {
      const Piece& piece = pieces.front();
      flatModel = tubular::flatPolyData(piece.flat, piece.shading, piece.surfaceNormals,
                                        piece.parameterized, millimetres ? piece.millimetres : 1.0);
      centrelines.push_back(piece.centreline);
    }
    else
    {
      // Side by side in colon order, each strip scaled by its own millimetres per unit over the
      // mean, so that lengths and widths compare between strips (a narrow segment's strip is
      // narrower); the plane's units are then the mean segment's, or millimetres.
      double mean = 0.0;
      for (const Piece& piece : pieces)
      {
        mean += piece.millimetres / count;
      }
      std::vector<const tubular::FlatMesh*> flats;
      std::vector<int> segments;
      std::vector<double> scales;
      std::vector<vtkPolyData*> sources;
      Eigen::MatrixX3d shading(0, 3), normals(0, 3);
      for (const Piece& piece : pieces)
      {
        flats.push_back(&piece.flat);
        segments.push_back(piece.segment);
        scales.push_back(piece.millimetres / mean);
        sources.push_back(piece.parameterized);
        shading.conservativeResize(shading.rows() + piece.shading.rows(), 3);
        shading.bottomRows(piece.shading.rows()) = piece.shading;
        normals.conservativeResize(normals.rows() + piece.surfaceNormals.rows(), 3);
        normals.bottomRows(piece.surfaceNormals.rows()) = piece.surfaceNormals;
      }
      tubular::FlatMesh joined = tubular::layOutStrips(flats, segments, scales, gap);
      int first = 0;
      for (size_t i = 0; i < pieces.size(); ++i)
      {
        joined.strips[i].centrelineFirst = first;
        joined.strips[i].centrelineCount = static_cast<int>(pieces[i].centreline.points.rows());
        first += joined.strips[i].centrelineCount;
        centrelines.push_back(pieces[i].centreline);
      }
      flatModel =
          tubular::flatPolyData(joined, shading, normals, sources, millimetres ? mean : 1.0);
    }
    this->SetProgress(0.97, "writing the outputs");

    flatNode->SetAndObservePolyData(flatModel);
    flatNode->SetAttribute("VirtualDissection.Method", pieces.front().map.method.c_str());
    if (flatNode->GetScene() && input->GetScene())
    {
      flatNode->SetNodeReferenceID("VirtualDissection.Input", input->GetID());
      flatNode->SetNodeReferenceID("VirtualDissection.Centreline", centrelineNode->GetID());
    }
    centrelineNode->SetMarkupType("Curve");
    centrelineNode->RemoveAllControlPoints();
    for (const tubular::Centreline& centreline : centrelines)
    {
      for (Eigen::Index i = 0; i < centreline.points.rows(); ++i)
      {
        centrelineNode->AddControlPoint(centreline.points(i, 0), centreline.points(i, 1),
                                        centreline.points(i, 2));
      }
    }
    if (centrelineModel)
    {
      centrelineModel->SetAndObservePolyData(polylines(centrelines));
    }

    // The report: the segments, their gaps, the repairs, where the map is not to scale.
    this->CylinderLength = 0.0;
    this->SegmentLengths.clear();
    this->SegmentGaps.clear();
    double area = 0.0, highArea = 0.0, worst = 1.0;
    for (size_t i = 0; i < pieces.size(); ++i)
    {
      this->CylinderLength += pieces[i].map.length;
      this->SegmentLengths.push_back(pieces[i].centrelineLength());
      if (i > 0)
      {
        this->SegmentGaps.push_back((pieces[i].firstEnd() - pieces[i - 1].secondEnd()).norm());
      }
      area += pieces[i].area;
      highArea += pieces[i].highArea;
      worst = std::max(worst, pieces[i].worst);
    }
    this->HighDistortionFraction = area > 0.0 ? highArea / area : 0.0;
    this->DistortionWarning.clear();
    if (this->HighDistortionFraction >= 0.01)
    {
      std::ostringstream warning;
      warning << std::fixed << std::setprecision(1) << "the map changes areas more than 3.7 times"
              << " over " << 100.0 * this->HighDistortionFraction
              << " % of the wall (area distortion up to " << worst << ", ";
      bool firstPlace = true;
      for (const Piece& piece : pieces)
      {
        if (piece.highArea <= 0.0)
        {
          continue;
        }
        warning << (firstPlace ? "" : "; ") << std::setprecision(0)
                << (count > 1 ? "in segment " + std::to_string(piece.segment) + " " : "")
                << "between " << 100.0 * piece.from / piece.map.length << " and "
                << 100.0 * piece.to / piece.map.length << " % of the length from the first end";
        firstPlace = false;
      }
      warning << "): shapes there are not to scale; the overlay DistortionArea shows where";
      this->DistortionWarning = warning.str();
    }
    this->Repaired = false;
    this->RepairDefect.clear();
    this->RepairSummary.clear();
    this->RepairMeanDistance = this->RepairMaxDistance = 0.0;
    double repairedVertices = 0.0;
    std::ostringstream report;
    for (const Piece& piece : pieces)
    {
      const std::string which =
          count > 1 ? "segment " + std::to_string(piece.segment) + ": " : std::string();
      if (piece.repair.repaired)
      {
        const double weight = std::max(1, piece.repair.vertices);
        this->RepairMeanDistance =
            (this->RepairMeanDistance * repairedVertices + piece.repair.meanDistance * weight) /
            (repairedVertices + weight);
        repairedVertices += weight;
        this->RepairMaxDistance = std::max(this->RepairMaxDistance, piece.repair.maxDistance);
        this->RepairDefect += (this->Repaired ? "; " : "") + which + piece.repair.defectAndPlace();
        this->RepairSummary += (this->Repaired ? "; " : "") + which + piece.repair.summary();
        this->Repaired = true;
        report << "Surface " << which << piece.repair.summary() << "\n";
      }
      for (const std::string& warning : piece.repair.warnings)
      {
        report << "Warning: " << which << warning << "\n";
      }
    }
    if (!this->DistortionWarning.empty())
    {
      report << "Warning: " << this->DistortionWarning << "\n";
    }
    const tubular::FlatMesh& shown = pieces.front().flat;
    if (count == 1)
    {
      report << "Method: " << pieces.front().map.method
             << ", cylinder length h = " << pieces.front().map.length << "\n"
             << "Flat view: " << shown.plane.vertexCount() << " vertices, "
             << shown.plane.faceCount() << " triangles on a 2 pi x h rectangle"
             << (millimetres ? " (in millimetres)" : "") << "\n"
             << "Centreline: " << pieces.front().centreline.points.rows() << " points\n";
      if (strips > 1)
      {
        report << std::fixed << std::setprecision(1) << "Shown in " << strips
               << " strips of equal length side by side, the first end at the bottom left, "
               << "each overlapping the next by " << overlapMm << " mm\n";
      }
    }
    else
    {
      if (strips != 1)
      {
        report << "Strips: one per segment (the surface holds " << count << " segments)\n";
      }
      report << "Method: " << pieces.front().map.method << "; " << count
             << " segments, each in its own strip, side by side in colon order"
             << (millimetres ? " (in millimetres)" : "") << ":\n";
      for (size_t i = 0; i < pieces.size(); ++i)
      {
        report << std::fixed << std::setprecision(1) << "  segment " << pieces[i].segment << ": "
               << this->SegmentLengths[i]
               << " mm along its centreline (h = " << std::setprecision(3) << pieces[i].map.length
               << "), " << pieces[i].flat.plane.faceCount() << " triangles";
        if (i + 1 < pieces.size())
        {
          report << std::setprecision(1) << "; then a gap of " << this->SegmentGaps[i]
                 << " mm (collapsed, not seen)";
        }
        report << "\n";
      }
    }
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
        !parseBoolean(get(OpenEndsParameter)))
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
    const tubular::FlatImageLayout layout =
        tubular::layoutFlatImage(tubular::flatExtent(flat->GetPolyData()), width, height);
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
  std::vector<tubular::Centreline> centrelines;
  if (navigation->flat.strips.empty())
  {
    centrelines.push_back(centrelineFromNode(centrelineNode, navigation->flat.length));
  }
  for (const tubular::FlatStrip& strip : navigation->flat.strips)
  {
    if (strip.centrelineCount < 2 ||
        strip.centrelineFirst + strip.centrelineCount > centrelineNode->GetNumberOfControlPoints())
    {
      throw tubular::InvalidInputError(
          std::string("centreline '") + centrelineNode->GetName() + "' has " +
          std::to_string(centrelineNode->GetNumberOfControlPoints()) +
          " points, fewer than the strips of flat model '" + flatNode->GetName() + "' need");
    }
    centrelines.push_back(centrelineFromNode(centrelineNode, strip.length, strip.centrelineFirst,
                                             strip.centrelineCount));
  }
  navigation->navigator = std::make_unique<tubular::FlatNavigator>(
      navigation->flat, std::move(centrelines), navigation->normals);
  navigation->vertexFaces.assign(navigation->flat.plane.vertexCount(), {});
  for (int f = 0; f < navigation->flat.plane.faceCount(); ++f)
  {
    for (int k = 0; k < 3; ++k)
    {
      navigation->vertexFaces[navigation->flat.plane.F(f, k)].push_back(f);
    }
  }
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
  query.centrelinePoint = navigation.navigator->centrelinePoint(hit);
  query.camera = navigation.navigator->cameraFor(hit);
  query.pixel = {x, y};
  query.valid = true;
  // The local scale: wall area over plane area of the faces that share a corner with the hit's.
  std::vector<int> around;
  for (int k = 0; k < 3; ++k)
  {
    const auto& faces = navigation.vertexFaces[navigation.flat.plane.F(hit.flatFace, k)];
    around.insert(around.end(), faces.begin(), faces.end());
  }
  std::sort(around.begin(), around.end());
  around.erase(std::unique(around.begin(), around.end()), around.end());
  double wall = 0.0, plane = 0.0;
  for (int f : around)
  {
    const auto& F = navigation.flat.plane.F;
    const Eigen::Vector3d a = navigation.flat.surface.row(F(f, 0)),
                          b = navigation.flat.surface.row(F(f, 1)),
                          c = navigation.flat.surface.row(F(f, 2));
    wall += 0.5 * (b - a).cross(c - a).norm();
    const Eigen::Vector3d p = navigation.flat.plane.V.row(F(f, 0)),
                          q = navigation.flat.plane.V.row(F(f, 1)),
                          r = navigation.flat.plane.V.row(F(f, 2));
    plane += 0.5 * std::abs((q - p).cross(r - p).z());
  }
  query.localScale = plane > 0.0 ? std::sqrt(wall / plane) : 0.0;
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
        tubular::layoutFlatImage(navigation->flat.extent(), width, height);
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
        tubular::layoutFlatImage(navigation->flat.extent(), width, height);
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
double vtkVirtualDissectionLogic::GetCameraViewAngle() const
{
  return this->Query->camera.viewAngle;
}

double vtkVirtualDissectionLogic::MarkSeen(const double position[3], const double focalPoint[3],
                                           const double viewUp[3], double viewAngle, double aspect)
{
  if (!this->Cache || !this->Cache->navigator)
  {
    return -1.0;
  }
  Navigation& navigation = *this->Cache;
  tubular::CameraPose camera;
  camera.position = Eigen::Vector3d(position[0], position[1], position[2]);
  camera.focalPoint = Eigen::Vector3d(focalPoint[0], focalPoint[1], focalPoint[2]);
  camera.viewUp = Eigen::Vector3d(viewUp[0], viewUp[1], viewUp[2]);
  camera.viewAngle = std::clamp(viewAngle, 1.0, 170.0);
  navigation.navigator->markSeen(camera, std::max(0.1, aspect), 60.0, navigation.seen);
  navigation.coverage = navigation.navigator->seenShare(navigation.seen);
  return navigation.coverage;
}

double vtkVirtualDissectionLogic::GetCoverage() const
{
  return this->Cache ? this->Cache->coverage : 0.0;
}

void vtkVirtualDissectionLogic::ResetCoverage()
{
  if (this->Cache)
  {
    std::fill(this->Cache->seen.begin(), this->Cache->seen.end(), 0);
    this->Cache->coverage = 0.0;
  }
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

double vtkVirtualDissectionLogic::GetLocalScale() const
{
  return this->Query->valid ? this->Query->localScale : 0.0;
}

int vtkVirtualDissectionLogic::GetStrip() const
{
  return this->Query->hit.strip;
}

int vtkVirtualDissectionLogic::GetSegment() const
{
  const auto& strips = this->Cache ? this->Cache->flat.strips : std::vector<tubular::FlatStrip>();
  const int strip = this->Query->hit.strip;
  return strip >= 0 && strip < static_cast<int>(strips.size()) ? strips[strip].segment : 1;
}

void vtkVirtualDissectionLogic::GetStripParameter(double parameter[2]) const
{
  parameter[0] = this->Query->hit.local.x();
  parameter[1] = this->Query->hit.local.y();
}

namespace
{
std::string joined(const std::vector<double>& values)
{
  std::ostringstream text;
  text << std::fixed << std::setprecision(2);
  for (size_t i = 0; i < values.size(); ++i)
  {
    text << (i ? "," : "") << values[i];
  }
  return text.str();
}
} // namespace

std::string vtkVirtualDissectionLogic::GetSegmentLengths() const
{
  return joined(this->SegmentLengths);
}

std::string vtkVirtualDissectionLogic::GetSegmentGaps() const
{
  return joined(this->SegmentGaps);
}
