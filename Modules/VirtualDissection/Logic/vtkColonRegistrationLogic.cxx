#include "vtkColonRegistrationLogic.h"

#include "Core/Cancel.h"
#include "Core/Errors.h"
#include "IO/MeshConversion.h"
#include "Parameterization/TubeParameterization.h"
#include "Registration/ColonRegistration.h"
#include "Scene/FlatModel.h"
#include "Scene/ParameterValues.h"
#include "Scene/ParameterizedModel.h"
#include "Scene/vtkTubularMarkupsNode.h"
#include "Scene/vtkTubularModelNode.h"
#include "Scene/vtkTubularParameterNode.h"
#include "Segmentation/SurfaceRepair.h"
#include "Shape/ParameterLocator.h"
#include "Unfolding/Centreline.h"
#include "Unfolding/FlatMesh.h"
#include "Unfolding/ShadingNormals.h"

#include <vtkCommand.h>
#include <vtkDoubleArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkTriangleFilter.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <new>
#include <sstream>
#include <vector>

vtkStandardNewMacro(vtkColonRegistrationLogic);

namespace
{

constexpr double kTwoPi = 6.283185307179586;
// A point farther than this from the source surface is mapped from its nearest surface point
// and called uncertain (mm).
constexpr double kOffSurface = 5.0;

// One segment of a scan ready for the registration: its surface and map, parameterized here
// when the model was a plain surface.
struct PreparedPiece
{
  vtkSmartPointer<vtkPolyData> parameterized;
  tubular::TriangleMesh mesh;
  tubular::CylindricalMap map;
};

// A scan: one segment, or all of a colon collapsed in places (in the order of its Segment
// numbers, along the colon).
struct PreparedScan
{
  std::vector<PreparedPiece> pieces;
  std::vector<tubular::ColonSurfacePiece> surfaces() const
  {
    std::vector<tubular::ColonSurfacePiece> out;
    for (const PreparedPiece& p : pieces)
    {
      out.push_back({&p.mesh, &p.map});
    }
    return out;
  }
};

} // namespace

struct vtkColonRegistrationLogic::Run
{
  PreparedScan source, target;
  tubular::ColonRegistration registration;
  // Per mapped point: source and target segments and map coordinates, and whether it is certain.
  std::vector<int> fromPiece, toPiece;
  std::vector<Eigen::Vector2d> from, to;
  std::vector<bool> certain;
};

vtkColonRegistrationLogic::vtkColonRegistrationLogic() = default;
vtkColonRegistrationLogic::~vtkColonRegistrationLogic() = default;

void vtkColonRegistrationLogic::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "MeanResidual: " << this->MeanResidual << "\n";
}

const char* vtkColonRegistrationLogic::GetParameterNames()
{
  static const std::string names = std::string(MethodParameter) + "," + LevelsParameter + "," +
                                   SourceSegmentParameter + "," + TargetSegmentParameter;
  return names.c_str();
}

void vtkColonRegistrationLogic::SetDefaultParameters(vtkTubularParameterNode* parameters)
{
  if (!parameters)
  {
    return;
  }
  parameters->SetModuleName("ColonRegistration");
  for (const auto& [name, value] : {std::pair<const char*, const char*>{MethodParameter, "stretch"},
                                    {LevelsParameter, "3"},
                                    {SourceSegmentParameter, "0"},
                                    {TargetSegmentParameter, "0"}})
  {
    if (!parameters->HasParameter(name))
    {
      parameters->SetParameter(name, value);
    }
  }
}

bool vtkColonRegistrationLogic::Fail(const std::string& message)
{
  this->ErrorMessage = "ColonRegistration: " + message;
  return false;
}

void vtkColonRegistrationLogic::SetProgress(double fraction, const std::string& text)
{
  this->ProgressText = text;
  this->InvokeEvent(vtkCommand::ProgressEvent, &fraction);
  if (this->CancelRequested.exchange(false))
  {
    throw tubular::CancelledError("the run was cancelled");
  }
}

namespace
{

std::string nameOf(vtkTubularModelNode* node)
{
  return node && node->GetName() ? node->GetName() : "";
}

vtkSmartPointer<vtkDoubleArray> pointArray(const char* name, int components, vtkIdType count)
{
  auto array = vtkSmartPointer<vtkDoubleArray>::New();
  array->SetName(name);
  array->SetNumberOfComponents(components);
  array->SetNumberOfTuples(count);
  return array;
}

// The flat model of a scan, as VirtualDissection writes it (one rectangle, parameter units).
vtkSmartPointer<vtkPolyData> flatModelOf(const PreparedPiece& scan, tubular::FlatMesh& flat)
{
  flat = tubular::unfoldToRectangle(scan.mesh, scan.map);
  const tubular::Centreline centreline = tubular::computeCentreline(scan.mesh, scan.map);
  const Eigen::MatrixX3d normals =
      tubular::flatSurfaceNormals(flat, tubular::vertexNormals(scan.mesh));
  const Eigen::MatrixX3d shading = tubular::centrelineViewNormals(flat, normals, centreline);
  return tubular::flatPolyData(flat, shading, normals, scan.parameterized, 1.0);
}

} // namespace

bool vtkColonRegistrationLogic::RegisterColons(
    vtkTubularModelNode* source, vtkTubularModelNode* target, vtkTubularParameterNode* parameters,
    vtkTubularMarkupsNode* sourcePoints, vtkTubularMarkupsNode* targetPoints,
    vtkTubularModelNode* sourceFlat, vtkTubularModelNode* targetFlat)
{
  const tubular::ClearOnExit clearCancel(this->CancelRequested);
  this->ErrorMessage.clear();
  if (!source || !source->GetPolyData())
  {
    return this->Fail("no source model");
  }
  if (!target || !target->GetPolyData())
  {
    return this->Fail("no target model");
  }
  if (sourcePoints && !targetPoints)
  {
    return this->Fail("source points were given but no node for the target points");
  }
  const auto get = [parameters](const char* key) -> const char*
  { return parameters ? parameters->GetParameter(key) : nullptr; };
  std::string which;
  try
  {
    const char* methodText = get(MethodParameter);
    const std::string method = methodText && *methodText ? methodText : "stretch";
    tubular::TubeParameterizationOptions parameterization;
    parameterization.method = tubular::methodFromName(method);
    tubular::ColonRegistrationOptions options;
    const auto levels = tubular::parseNumbers(get(LevelsParameter), "Levels", 1);
    if (!levels.empty())
    {
      if (!(levels[0] >= 0.0 && levels[0] <= 5.0 && levels[0] == std::floor(levels[0])))
      {
        throw tubular::InvalidInputError(std::string("Levels must be a whole number from 0 to 5, "
                                                     "not ") +
                                         get(LevelsParameter));
      }
      options.levels = static_cast<int>(levels[0]);
    }

    auto run = std::make_unique<Run>();
    // Each scan: the segment asked for, or every segment of a colon collapsed in places, each
    // parameterized unless it already is.
    const auto prepare = [&](vtkTubularModelNode* node, const char* segmentKey, double start,
                             const std::string& role, PreparedScan& scan)
    {
      which = role + " '" + nameOf(node) + "': ";
      vtkPolyData* whole = node->GetPolyData();
      const char* chosen = get(segmentKey);
      const bool all =
          tubular::segmentCount(whole) > 1 && (!chosen || !*chosen || std::string(chosen) == "0");
      std::vector<vtkSmartPointer<vtkPolyData>> surfaces;
      if (all)
      {
        for (int k = 1; k <= tubular::segmentCount(whole); ++k)
        {
          surfaces.push_back(tubular::segmentOf(whole, k));
        }
      }
      else
      {
        surfaces.push_back(tubular::chosenSegment(whole, chosen));
      }
      for (size_t k = 0; k < surfaces.size(); ++k)
      {
        const std::string part = surfaces.size() > 1
                                     ? " (segment " + std::to_string(k + 1) + " of " +
                                           std::to_string(surfaces.size()) + ")"
                                     : "";
        which = role + " '" + nameOf(node) + "'" + part + ": ";
        PreparedPiece piece;
        vtkNew<vtkTriangleFilter> triangles;
        triangles->SetInputData(surfaces[k]);
        triangles->PassLinesOff();
        triangles->PassVertsOff();
        triangles->Update();
        piece.parameterized = triangles->GetOutput();
        std::string problem;
        if (!tubular::readParameterizedModel(piece.parameterized, piece.mesh, piece.map, problem))
        {
          tubular::TubeParameterizationOptions options = parameterization;
          const double from = start + 0.3 * k / surfaces.size(), span = 0.3 / surfaces.size();
          options.progress = [&](double fraction, const std::string& what) {
            this->SetProgress(from + span * fraction,
                              "parameterizing the " + role + part + ": " + what);
          };
          tubular::SurfaceRepairReport repair;
          const tubular::TubeParameterization result = tubular::parameterizeRepairedTube(
              tubular::toTriangleMesh(piece.parameterized), options,
              tubular::tubeRepairOptions(nullptr, nullptr), repair);
          piece.parameterized = tubular::parameterizedPolyData(result, piece.parameterized);
          tubular::recordRepair(piece.parameterized, repair);
          piece.mesh = result.tube.mesh;
          piece.map = result.map;
        }
        scan.pieces.push_back(std::move(piece));
      }
    };
    this->SetProgress(0.0, "reading the source");
    prepare(source, SourceSegmentParameter, 0.0, "source", run->source);
    this->SetProgress(0.3, "reading the target");
    prepare(target, TargetSegmentParameter, 0.3, "target", run->target);
    which = "registering '" + nameOf(source) + "' to '" + nameOf(target) + "': ";
    if ((sourceFlat || targetFlat) &&
        (run->source.pieces.size() > 1 || run->target.pieces.size() > 1))
    {
      throw tubular::InvalidInputError(
          "the flat models are written for scans of one segment; with a colon collapsed in "
          "places choose a segment (SourceSegment, TargetSegment) or leave the flat models out");
    }

    options.progress = [this](double fraction, const std::string& stage)
    { this->SetProgress(0.6 + 0.3 * fraction, "registering: " + stage); };
    run->registration =
        tubular::registerColons(run->source.surfaces(), run->target.surfaces(), options);
    const tubular::ColonRegistration& registration = run->registration;

    which.clear();
    // The points, found again on the target.
    this->SetProgress(0.9, "mapping the points");
    std::vector<std::unique_ptr<tubular::shape::ParameterLocator>> onTarget;
    for (const PreparedPiece& piece : run->target.pieces)
    {
      onTarget.push_back(std::make_unique<tubular::shape::ParameterLocator>(piece.mesh, piece.map));
    }
    vtkNew<vtkTubularMarkupsNode> mapped;
    int uncertain = 0, inGaps = 0;
    if (sourcePoints)
    {
      std::vector<std::unique_ptr<tubular::MapPointLocator>> onSource;
      for (const PreparedPiece& piece : run->source.pieces)
      {
        onSource.push_back(std::make_unique<tubular::MapPointLocator>(piece.mesh, piece.map));
      }
      mapped->SetMarkupType("Fiducial");
      for (int k = 0; k < sourcePoints->GetNumberOfControlPoints(); ++k)
      {
        double p[3];
        sourcePoints->GetNthControlPointPosition(k, p);
        // On the source segment nearest the point.
        double distance = std::numeric_limits<double>::infinity();
        Eigen::Vector2d u = Eigen::Vector2d::Zero();
        int piece = 0;
        for (size_t s = 0; s < onSource.size(); ++s)
        {
          double d = 0.0;
          const Eigen::Vector2d at = onSource[s]->locate(Eigen::Vector3d(p[0], p[1], p[2]), &d);
          if (d < distance)
          {
            distance = d;
            u = at;
            piece = static_cast<int>(s);
          }
        }
        const tubular::ColonMappedPoint v = registration.mapPoint(piece, u(0), u(1));
        const Eigen::Vector3d q = onTarget[static_cast<size_t>(v.piece)]
                                      ->locate(v.coordinates(0), v.coordinates(1))
                                      .point;
        const int id =
            mapped->AddControlPoint(q.x(), q.y(), q.z(), sourcePoints->GetNthControlPointLabel(k));
        std::string description = sourcePoints->GetNthControlPointDescription(k)
                                      ? sourcePoints->GetNthControlPointDescription(k)
                                      : "";
        std::ostringstream note;
        note << std::fixed << std::setprecision(1);
        if (v.inGap)
        {
          note << "uncertain: in a stretch collapsed in the target scan (placed at the nearer "
                  "end of the gap, where the wall is seen again)";
          ++inGaps;
        }
        else if (!v.inside)
        {
          note << "uncertain: beyond an end of one of the scans (mapped by the nearest wall both "
                  "hold)";
        }
        else if (distance > kOffSurface)
        {
          note << "uncertain: " << distance << " mm off the source surface (mapped from its "
               << "nearest wall point)";
        }
        const bool certain = note.str().empty();
        if (!certain)
        {
          ++uncertain;
          description += (description.empty() ? "" : "; ") + note.str();
        }
        mapped->SetNthControlPointDescription(id, description.c_str());
        run->fromPiece.push_back(piece);
        run->toPiece.push_back(v.piece);
        run->from.push_back(u);
        run->to.push_back(v.coordinates);
        run->certain.push_back(certain);
      }
    }

    // The flat models with the correspondence.
    vtkSmartPointer<vtkPolyData> sourceFlatModel, targetFlatModel;
    if (sourceFlat)
    {
      this->SetProgress(0.93, "the source's flat model");
      tubular::FlatMesh flat;
      sourceFlatModel = flatModelOf(run->source.pieces.front(), flat);
      const vtkIdType count = flat.plane.vertexCount();
      auto coordinates = pointArray("TargetFlatCoordinates", 2, count);
      auto position = pointArray("TargetSurfacePosition", 3, count);
      auto inside = pointArray("RegistrationInside", 1, count);
      for (vtkIdType v = 0; v < count; ++v)
      {
        bool both = false;
        const Eigen::Vector2d t = registration.map(flat.plane.V(v, 0), flat.plane.V(v, 1), &both);
        const Eigen::Vector3d x = onTarget.front()->locate(t(0), t(1)).point;
        coordinates->SetTuple2(v, t(0), t(1));
        position->SetTuple3(v, x.x(), x.y(), x.z());
        inside->SetValue(v, both ? 1.0 : 0.0);
      }
      sourceFlatModel->GetPointData()->AddArray(coordinates);
      sourceFlatModel->GetPointData()->AddArray(position);
      sourceFlatModel->GetPointData()->AddArray(inside);
    }
    if (targetFlat)
    {
      this->SetProgress(0.96, "the target's flat model");
      tubular::FlatMesh flat;
      targetFlatModel = flatModelOf(run->target.pieces.front(), flat);
    }

    // Every step done: the outputs.
    if (targetPoints && sourcePoints)
    {
      targetPoints->SetMarkupType("Fiducial");
      targetPoints->RemoveAllControlPoints();
      for (int k = 0; k < mapped->GetNumberOfControlPoints(); ++k)
      {
        double q[3];
        mapped->GetNthControlPointPosition(k, q);
        const int id =
            targetPoints->AddControlPoint(q[0], q[1], q[2], mapped->GetNthControlPointLabel(k));
        targetPoints->SetNthControlPointDescription(id, mapped->GetNthControlPointDescription(k));
      }
    }
    if (sourceFlat)
    {
      sourceFlat->SetAndObservePolyData(sourceFlatModel);
    }
    if (targetFlat)
    {
      targetFlat->SetAndObservePolyData(targetFlatModel);
    }
    this->AxialOffset = registration.axialOffset();
    this->AngularOffset = registration.angularOffset() * 180.0 / M_PI;
    this->TwistRange = registration.twistRange() * 180.0 / M_PI;
    this->MeanResidual = registration.meanResidual();
    this->Correlation = registration.correlation();
    this->Contrast = registration.contrast();
    this->PoorMatch = registration.poorMatch();
    this->Reversed = registration.reversed();
    this->MinimumJacobian = registration.minimumJacobian();
    this->Points = static_cast<int>(run->from.size());
    this->UncertainPoints = uncertain;

    std::ostringstream report;
    const auto segments = [](const PreparedScan& scan)
    {
      return scan.pieces.size() > 1 ? ", " + std::to_string(scan.pieces.size()) + " segments"
                                    : std::string();
    };
    report << std::fixed << std::setprecision(1) << "Registered '" << nameOf(source) << "' ("
           << registration.sourceLength() << " mm along its centreline" << segments(run->source)
           << ") to '" << nameOf(target) << "' (" << registration.targetLength() << " mm"
           << segments(run->target) << ")"
           << (registration.reversed() ? ", its first end the target's last" : "") << "\n"
           << "  axial offset " << this->AxialOffset << " mm, angular offset "
           << this->AngularOffset << " degrees, twist over the colon " << this->TwistRange
           << " degrees\n"
           << std::setprecision(2) << "  mean residual " << this->MeanResidual
           << " mm, correlation " << this->Correlation << " (" << registration.coarseCorrelation()
           << " coarse), contrast " << this->Contrast << ", smallest Jacobian "
           << this->MinimumJacobian << "\n";
    if (this->PoorMatch)
    {
      report << "  POOR MATCH: the two walls share too little structure (folds that line up); "
                "do not trust the mapped points\n";
    }
    if (sourcePoints)
    {
      report << "  " << this->Points << " point" << (this->Points == 1 ? "" : "s") << " mapped, "
             << uncertain << " uncertain";
      if (inGaps > 0)
      {
        report << " (" << inGaps << " in stretches collapsed in the target)";
      }
      report << "\n";
    }
    const tubular::ColonRegistrationStatistics& times = registration.statistics();
    report << std::setprecision(2) << "  times: wall images " << times.features
           << " s, along and around " << times.axial + times.angular << " s, refinement "
           << times.refinement << " s\n";
    this->Report = report.str();
    this->Last = std::move(run);
    this->SetProgress(1.0, "done");
    return true;
  }
  catch (const tubular::CancelledError&)
  {
    return this->Fail("the run was cancelled; nothing was changed");
  }
  catch (const tubular::Error& error)
  {
    return this->Fail(which + error.what());
  }
  catch (const std::bad_alloc&)
  {
    return this->Fail(which + "not enough memory for colons this long; nothing was changed");
  }
  catch (const std::exception& error)
  {
    return this->Fail(which + error.what());
  }
}

bool vtkColonRegistrationLogic::WriteImage(const char* path)
{
  if (!this->Last)
  {
    return this->Fail("no registration to draw: run RegisterColons first");
  }
  if (!path || !*path)
  {
    return this->Fail("no file name for the image");
  }
  const tubular::ColonRegistration& registration = this->Last->registration;
  const Eigen::MatrixXd& a = registration.sourceWall();
  const Eigen::MatrixXd& b = registration.targetWall();
  const double step = registration.wallStep();
  // Pixels: the angle across (2 per sample around), the length down at up to 1 px per mm (the
  // longer colon at most 1200 px).
  const double longest = std::max(a.cols(), b.cols()) * step;
  const double pxPerMm = std::min(1.0, 1200.0 / longest);
  const int panel = static_cast<int>(2 * a.rows()), gap = 120, margin = 10;
  const int width = 2 * panel + gap + 2 * margin;
  const int height = static_cast<int>(std::ceil(longest * pxPerMm)) + 2 * margin;
  vtkNew<vtkImageData> image;
  image->SetDimensions(width, height, 1);
  image->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  auto* pixels = static_cast<unsigned char*>(image->GetScalarPointer());
  std::fill(pixels, pixels + 3 * width * height, static_cast<unsigned char>(255));
  // Row 0 of a VTK image is the bottom: the first end at the top.
  const auto put = [&](int x, int y, const std::array<unsigned char, 3>& colour)
  {
    if (x < 0 || y < 0 || x >= width || y >= height)
    {
      return;
    }
    unsigned char* p = pixels + 3 * (static_cast<size_t>(height - 1 - y) * width + x);
    std::copy(colour.begin(), colour.end(), p);
  };
  // The wall images in grey: the folds and polyps (nearer the centreline) dark.
  double spread = 0.0;
  for (const Eigen::MatrixXd* wall : {&a, &b})
  {
    spread = std::max(spread, std::sqrt(wall->squaredNorm() / std::max<double>(1, wall->size())));
  }
  spread = std::max(spread, 1e-9);
  for (int side = 0; side < 2; ++side)
  {
    const Eigen::MatrixXd& wall = side ? b : a;
    const int left = margin + side * (panel + gap);
    const int rows = static_cast<int>(std::ceil(wall.cols() * step * pxPerMm));
    for (int y = 0; y < rows; ++y)
    {
      const int ring =
          std::min<int>(static_cast<int>(wall.cols()) - 1, static_cast<int>(y / (pxPerMm * step)));
      // A gap (a stretch collapsed in that scan) holds no wall: left blank, not drawn as wall.
      if (!(side ? registration.targetHolds(ring * step) : registration.sourceHolds(ring * step)))
      {
        continue;
      }
      for (int x = 0; x < panel; ++x)
      {
        const int around = std::min<int>(static_cast<int>(wall.rows()) - 1, x / 2);
        const double value = std::clamp(0.5 + wall(around, ring) / (6.0 * spread), 0.0, 1.0);
        const auto grey = static_cast<unsigned char>(40 + 200 * value);
        put(left + x, margin + y, {grey, grey, grey});
      }
    }
  }
  const auto line =
      [&](double x0, double y0, double x1, double y1, const std::array<unsigned char, 3>& colour)
  {
    const int steps = static_cast<int>(std::max(std::abs(x1 - x0), std::abs(y1 - y0))) + 1;
    for (int k = 0; k <= steps; ++k)
    {
      const double f = static_cast<double>(k) / steps;
      put(static_cast<int>(std::lround(x0 + f * (x1 - x0))),
          static_cast<int>(std::lround(y0 + f * (y1 - y0))), colour);
    }
  };
  // The matched folds: rings of the source whose mean lies deepest within 8 mm (a fold's
  // crescent pulls the ring's mean in), joined to where the map takes them.
  const int rings = static_cast<int>(a.cols());
  std::vector<double> mean(rings);
  for (int j = 0; j < rings; ++j)
  {
    mean[j] = a.col(j).mean();
  }
  double meanSpread = 0.0;
  for (double m : mean)
  {
    meanSpread += m * m;
  }
  meanSpread = std::sqrt(meanSpread / std::max(1, rings));
  const int reach = std::max(1, static_cast<int>(std::lround(8.0 / step)));
  int folds = 0;
  for (int j = reach; j + reach < rings; ++j)
  {
    const bool deepest = std::all_of(mean.begin() + (j - reach), mean.begin() + (j + reach + 1),
                                     [&](double m) { return m >= mean[j]; });
    if (!deepest || mean[j] > -meanSpread)
    {
      continue;
    }
    const Eigen::Vector2d t = registration.mapImage(M_PI, j * step);
    if (!registration.sourceHolds(j * step) || !registration.targetHolds(t(1)))
    {
      continue;
    }
    const std::array<unsigned char, 3> colour = folds++ % 2
                                                    ? std::array<unsigned char, 3>{40, 120, 220}
                                                    : std::array<unsigned char, 3>{230, 150, 30};
    line(margin + panel, margin + j * step * pxPerMm, margin + panel + gap, margin + t(1) * pxPerMm,
         colour);
  }
  // The points: a ring in each panel, one colour per point, grey when uncertain.
  static const std::array<std::array<unsigned char, 3>, 6> palette = {
      {{220, 30, 30}, {30, 170, 60}, {30, 90, 230}, {220, 120, 0}, {170, 30, 200}, {0, 170, 190}}};
  for (size_t k = 0; k < this->Last->from.size(); ++k)
  {
    const std::array<unsigned char, 3> colour = this->Last->certain[k]
                                                    ? palette[k % palette.size()]
                                                    : std::array<unsigned char, 3>{128, 128, 128};
    for (int side = 0; side < 2; ++side)
    {
      const Eigen::Vector2d u =
          side ? registration.targetImagePosition(this->Last->toPiece[k], this->Last->to[k](0),
                                                  this->Last->to[k](1))
               : registration.sourceImagePosition(this->Last->fromPiece[k], this->Last->from[k](0),
                                                  this->Last->from[k](1));
      const double cx = margin + side * (panel + gap) + u(0) / kTwoPi * panel;
      const double cy = margin + u(1) * pxPerMm;
      for (int r = 5; r <= 7; ++r)
      {
        for (int s = 0; s < 64; ++s)
        {
          put(static_cast<int>(std::lround(cx + r * std::cos(kTwoPi * s / 64))),
              static_cast<int>(std::lround(cy + r * std::sin(kTwoPi * s / 64))), colour);
        }
      }
    }
  }
  // Written under a temporary name, then renamed: no partial image.
  const std::string final = path;
  const std::string temporary = final + ".partial.png";
  vtkNew<vtkPNGWriter> writer;
  writer->SetInputData(image);
  writer->SetFileName(temporary.c_str());
  writer->Write();
  std::error_code error;
  if (writer->GetErrorCode() != 0 || !std::filesystem::exists(temporary, error))
  {
    std::filesystem::remove(temporary, error);
    return this->Fail("the image '" + final + "' could not be written");
  }
  std::filesystem::rename(temporary, final, error);
  if (error)
  {
    std::filesystem::remove(temporary, error);
    return this->Fail("the image '" + final + "' could not be written: " + error.message());
  }
  return true;
}
