#include "PlateDesignRun.h"

#include "Core/Errors.h"
#include "IO/AtomicFile.h"
#include "IO/MarkupsIO.h"
#include "IO/MeshConversion.h"
#include "IO/MeshIO.h"
#include "IO/OutputFolder.h"
#include "IO/ReportText.h"
#include "Mesh/MeshConnectivity.h"
#include "Mesh/MeshGeometry.h"
#include "Mesh/MeshTopology.h"
#include "Mesh/TriangleTree.h"
#include "Plates/SolidPlate.h"
#include "Rendering/ChartRenderer.h"
#include "Rendering/DisplayCheck.h"
#include "Rendering/IsolatedDrawing.h"
#include "Rendering/SurfaceRenderer.h"
#include "Scene/vtkTubularMarkupsNode.h"

#include <vtkAppendPolyData.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <iomanip>
#include <sstream>
#include <unistd.h>

namespace fs = std::filesystem;

namespace tubular::platedesign
{

namespace
{

constexpr const char* kMarker = ".platedesign";
constexpr double kTwoPi = 2.0 * M_PI;

double wrapAngle(double a)
{
  a = std::fmod(a, kTwoPi);
  return a < 0.0 ? a + kTwoPi : a;
}

// Crossing-number test of (x, y) against a closed polygon.
bool insidePolygon(const std::vector<Eigen::Vector2d>& polygon, double x, double y)
{
  bool inside = false;
  for (size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++)
  {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[j];
    if ((a.y() > y) != (b.y() > y))
    {
      const double xCross = a.x() + (y - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (x < xCross)
      {
        inside = !inside;
      }
    }
  }
  return inside;
}

std::vector<int> regionFromBox(const ShapeModelFolder& model, const std::array<double, 4>& box)
{
  const auto [a0, a1, t0, t1] = box;
  for (double v : box)
  {
    if (!std::isfinite(v))
    {
      throw InvalidInputError(
          "regionBox: the values must be numbers (angle0,angle1,axial0,axial1)");
    }
  }
  if (!(t0 >= 0.0 && t1 <= 1.0 && t0 < t1))
  {
    throw InvalidInputError("regionBox: the axial range " + fixedNumber(t0, 3) + ".." +
                            fixedNumber(t1, 3) +
                            " must lie in [0, 1] (fractions of h) with axial0 < axial1");
  }
  if (std::abs(a1 - a0) >= kTwoPi)
  {
    throw InvalidInputError("regionBox: the angle range spans the whole circumference; a plate "
                            "covers part of it (give angle0,angle1 in radians)");
  }
  const double start = wrapAngle(a0), end = wrapAngle(a1);
  std::vector<int> region;
  for (int k = 0; k < model.landmarkCount(); ++k)
  {
    const double angle = wrapAngle(model.parameters(k, 0)),
                 axial = model.parameters(k, 1) / model.length;
    // angle0 > angle1 (after wrapping) goes across the seam at 0 = 2 pi.
    const bool inAngle =
        start <= end ? (angle >= start && angle <= end) : (angle >= start || angle <= end);
    if (inAngle && axial >= t0 - 1e-12 && axial <= t1 + 1e-12)
    {
      region.push_back(k);
    }
  }
  return region;
}

std::vector<int> regionFromMask(const ShapeModelFolder& model, const std::string& name)
{
  vtkDataArray* mask = model.model->GetPointData()->GetArray(name.c_str());
  if (!mask)
  {
    std::string names;
    for (int i = 0; i < model.model->GetPointData()->GetNumberOfArrays(); ++i)
    {
      const char* n = model.model->GetPointData()->GetArrayName(i);
      names += (names.empty() ? "" : ", ") + std::string(n ? n : "?");
    }
    throw InvalidInputError("regionMask: model.vtp has no point array '" + name +
                            "' (its point arrays: " + names + ")");
  }
  std::vector<int> region;
  for (int k = 0; k < model.landmarkCount(); ++k)
  {
    if (mask->GetComponent(k, 0) != 0.0)
    {
      region.push_back(k);
    }
  }
  return region;
}

std::vector<int> regionFromCurve(const ShapeModelFolder& model, const std::string& path)
{
  vtkSmartPointer<vtkTubularMarkupsNode> curve = readMarkups(path);
  const int n = curve->GetNumberOfControlPoints();
  if (n < 3)
  {
    throw InvalidInputError("regionCurve '" + path + "' has " + std::to_string(n) +
                            " points; a closed curve around the region needs at least 3");
  }
  // Each curve point at the parameters of its closest point on the mean (interpolated in the
  // triangle, the angles of a triangle across the seam unwrapped), the angles unwrapped along
  // the curve so that a curve across the seam stays one polygon.
  const TriangleTree tree(model.mean.V, model.mean.F);
  std::vector<Eigen::Vector2d> polygon;
  for (int i = 0; i < n; ++i)
  {
    double p[3];
    curve->GetNthControlPointPosition(i, p);
    const TriangleTree::ClosestPoint c = tree.closestPoint(Eigen::Vector3d(p[0], p[1], p[2]));
    const double first = model.parameters(model.mean.F(c.face, 0), 0);
    Eigen::Vector2d uv = Eigen::Vector2d::Zero();
    for (int k = 0; k < 3; ++k)
    {
      const int v = model.mean.F(c.face, k);
      double angle = model.parameters(v, 0);
      angle += kTwoPi * std::round((first - angle) / kTwoPi);
      uv += c.barycentric(k) * Eigen::Vector2d(angle, model.parameters(v, 1));
    }
    if (!polygon.empty())
    {
      uv.x() += kTwoPi * std::round((polygon.back().x() - uv.x()) / kTwoPi);
    }
    polygon.push_back(uv);
  }
  std::vector<int> region;
  for (int k = 0; k < model.landmarkCount(); ++k)
  {
    for (const double shift : {-kTwoPi, 0.0, kTwoPi, 2.0 * kTwoPi, -2.0 * kTwoPi})
    {
      if (insidePolygon(polygon, model.parameters(k, 0) + shift, model.parameters(k, 1)))
      {
        region.push_back(k);
        break;
      }
    }
  }
  return region;
}

// +1 when the mean's grid triangles face away from the bone, -1 otherwise.
double outwardSign(const TriangleMesh& mean)
{
  const MeshConnectivity c = buildConnectivity(mean);
  const double volume = cappedSignedVolume(mean, boundaryLoops(mean, c));
  return volume >= 0.0 ? 1.0 : -1.0;
}

TriangleMesh patchMesh(const Eigen::Matrix<double, Eigen::Dynamic, 3>& points, const Faces& faces)
{
  TriangleMesh m;
  m.V = points;
  m.F = faces;
  return m;
}

vtkSmartPointer<vtkPolyData> withPlateId(const TriangleMesh& mesh, int id)
{
  vtkSmartPointer<vtkPolyData> poly = toPolyData(mesh);
  vtkNew<vtkIntArray> ids;
  ids->SetName("PlateId");
  ids->SetNumberOfTuples(mesh.faceCount());
  ids->FillValue(id);
  poly->GetCellData()->AddArray(ids);
  return poly;
}

void writeText(const std::string& path, const std::string& text)
{
  writeFileAtomically(path, {text});
}

} // namespace

std::vector<int> selectRegion(const ShapeModelFolder& model, const RegionSpec& region)
{
  const int given =
      (region.box ? 1 : 0) + (region.mask.empty() ? 0 : 1) + (region.curvePath.empty() ? 0 : 1);
  if (given == 0)
  {
    throw InvalidInputError("no region of contact: give regionBox (angle0,angle1,axial0,axial1), "
                            "regionMask (a point array of model.vtp) or regionCurve (.mrk.json)");
  }
  if (given > 1)
  {
    throw InvalidInputError("give one region of contact (regionBox, regionMask or regionCurve), "
                            "not " +
                            std::to_string(given));
  }
  std::vector<int> selected;
  std::string what;
  if (region.box)
  {
    selected = regionFromBox(model, *region.box);
    what = "regionBox";
  }
  else if (!region.mask.empty())
  {
    selected = regionFromMask(model, region.mask);
    what = "regionMask '" + region.mask + "'";
  }
  else
  {
    selected = regionFromCurve(model, region.curvePath);
    what = "regionCurve '" + region.curvePath + "'";
  }
  if (selected.empty())
  {
    throw InvalidInputError(what + " selects no landmark of the mean: the region of contact is "
                                   "empty");
  }
  if (selected.size() < 10)
  {
    throw InvalidInputError(what + " selects " + std::to_string(selected.size()) +
                            " landmarks of the mean; a region of contact needs at least 10");
  }
  return selected;
}

PlateOnBone plateOnClusterMean(const ShapeModelFolder& model, const std::vector<int>& members,
                               const std::vector<int>& region, const Faces& regionFaces,
                               const plates::Patch& centre, double gap)
{
  PlateOnBone out;
  out.bone = model.mean;
  if (!members.empty())
  {
    out.bone.V.setZero();
    for (int i : members)
    {
      out.bone.V += model.subjects.at(i) / static_cast<double>(members.size());
    }
  }
  const plates::Patch site = out.bone.V(region, Eigen::all);
  plates::Patch placed = plates::procrustes(centre, site).apply(centre);
  // Outward: the region's area-weighted normal on the bone (the grid's faces face outward).
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  const TriangleMesh siteMesh = patchMesh(site, regionFaces);
  for (int f = 0; f < siteMesh.faceCount(); ++f)
  {
    const Eigen::Vector3d a = siteMesh.V.row(siteMesh.F(f, 0)),
                          b = siteMesh.V.row(siteMesh.F(f, 1)),
                          c = siteMesh.V.row(siteMesh.F(f, 2));
    normal += (b - a).cross(c - a);
  }
  normal = normal.norm() > 0.0 ? Eigen::Vector3d(normal.normalized()) : Eigen::Vector3d::UnitZ();
  const TriangleTree tree(out.bone.V, out.bone.F);
  const auto clearance = [&](const plates::Patch& p)
  {
    double least = std::numeric_limits<double>::infinity();
    for (Eigen::Index v = 0; v < p.rows(); ++v)
    {
      const Eigen::Vector3d q = p.row(v).transpose();
      const TriangleTree::ClosestPoint hit = tree.closestPoint(q);
      const Eigen::Vector3d a = out.bone.V.row(out.bone.F(hit.face, 0)),
                            b = out.bone.V.row(out.bone.F(hit.face, 1)),
                            c = out.bone.V.row(out.bone.F(hit.face, 2));
      const double side = (q - hit.point).dot((b - a).cross(c - a));
      least = std::min(least, side < 0.0 ? -hit.distance : hit.distance);
    }
    return least;
  };
  // Moved out until its least clearance reaches the gap (a few steps: the clearance grows by
  // about the step along a normal close to the surface's).
  for (int step = 0; step < 20; ++step)
  {
    const double least = clearance(placed);
    if (least >= gap - 1e-9)
    {
      break;
    }
    placed.rowwise() += ((gap - least) * 1.02 + 1e-6) * normal.transpose();
  }
  out.plate = patchMesh(placed, regionFaces);
  out.smallestClearance = clearance(placed);
  return out;
}

Faces regionFaces(const ShapeModelFolder& model, const std::vector<int>& region)
{
  std::vector<int> index(model.landmarkCount(), -1);
  for (size_t i = 0; i < region.size(); ++i)
  {
    index[region[i]] = static_cast<int>(i);
  }
  const bool flip = outwardSign(model.mean) < 0.0;
  std::vector<std::array<int, 3>> faces;
  for (int f = 0; f < model.mean.faceCount(); ++f)
  {
    const int a = index[model.mean.F(f, 0)], b = index[model.mean.F(f, 1)],
              c = index[model.mean.F(f, 2)];
    if (a >= 0 && b >= 0 && c >= 0)
    {
      faces.push_back(flip ? std::array<int, 3>{a, c, b} : std::array<int, 3>{a, b, c});
    }
  }
  Faces F(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f)
  {
    F.row(static_cast<Eigen::Index>(f)) << faces[f][0], faces[f][1], faces[f][2];
  }
  return F;
}

DesignResult designPlates(const std::string& modelFolder, const DesignSettings& settings,
                          const std::string& outputFolder, const std::string& commandLine)
{
  const auto started = std::chrono::steady_clock::now();
  std::vector<std::pair<std::string, double>> times;
  auto lap = [&, last = started](const std::string& stage) mutable
  {
    const auto now = std::chrono::steady_clock::now();
    times.emplace_back(stage, std::chrono::duration<double>(now - last).count());
    last = now;
  };
  const auto say = [&](double f, const std::string& stage)
  {
    if (settings.progress)
    {
      settings.progress(f, stage);
    }
  };
  // Everything that can be checked first.
  say(0.0, "reading the model");
  if (settings.pictures)
  {
    requireRendering();
  }
  if (!(settings.thickness > 0.0 && std::isfinite(settings.thickness)))
  {
    throw InvalidInputError("thickness must be a positive number of mm");
  }
  if (!(settings.gap >= 0.0 && std::isfinite(settings.gap)))
  {
    throw InvalidInputError("gap must be zero or a positive number of mm");
  }
  if (settings.plates < 1 || settings.maxPlates < 1 || settings.restarts < 0)
  {
    throw InvalidInputError("plates and maxPlates must be at least 1, restarts at least 0");
  }
  const ShapeModelFolder model = readShapeModelFolder(modelFolder);
  const int ns = model.subjectCount();
  if (settings.plates > ns)
  {
    throw InvalidInputError("plates = " + std::to_string(settings.plates) + " is more than the " +
                            std::to_string(ns) + " subjects of the model in '" + modelFolder + "'");
  }
  const FolderLock lock(outputFolder, "PlateDesign");
  checkOutputFolder(outputFolder, kMarker, "PlateDesign", {modelFolder, settings.region.curvePath});
  DesignResult result;
  result.ids = model.ids;
  result.region = selectRegion(model, settings.region);
  const Faces faces = regionFaces(model, result.region);
  const int nv = static_cast<int>(result.region.size());
  if (faces.rows() == 0)
  {
    throw InvalidInputError("the region of contact holds no triangle of the mean (its " +
                            std::to_string(nv) + " landmarks are not neighbours)");
  }
  {
    const TopologyReport t =
        analyzeTopology(patchMesh(model.mean.V(result.region, Eigen::all), faces));
    if (!t.isCleanManifold())
    {
      throw InvalidInputError(
          "the region of contact is not one connected patch of the mean (" +
          std::to_string(t.componentCount) + " pieces" +
          (t.nonManifoldVertexCount > 0
               ? ", " + std::to_string(t.nonManifoldVertexCount) + " landmarks where parts touch"
               : std::string()) +
          "); draw one region");
    }
  }
  lap("reading the model and the region");

  // The ROC of every subject, aligned.
  say(0.05, "aligning the regions of contact");
  std::vector<plates::Patch> rocs(ns);
  for (int i = 0; i < ns; ++i)
  {
    rocs[i] = model.subjects[i](result.region, Eigen::all);
  }
  const plates::Patch frame = model.mean.V(result.region, Eigen::all);
  const std::vector<plates::Patch> aligned = plates::alignPatches(rocs, frame);
  lap("aligning the regions of contact");

  plates::ClusteringSettings cs;
  cs.maxPlates = std::max(std::min(settings.maxPlates, ns), settings.plates);
  cs.restarts = settings.restarts;
  cs.seed = settings.seed;
  cs.keepGoing = settings.keepGoing;
  cs.progress = [&](double f, const std::string& stage) { say(0.1 + 0.6 * f, stage); };
  result.clusterings = plates::clusterPatches(aligned, cs);
  result.chosen = settings.plates - 1;
  lap("clustering");
  // The fit above is in-sample (each subject helped to make its plate); a new patient's is not.
  if (ns >= 2)
  {
    say(0.7, "leave-one-out fit");
    result.leaveOneOut = plates::leaveOneOutFits(aligned, result.clusterings);
  }
  lap("leave-one-out fit");

  // The files, in a temporary folder beside the output folder.
  say(0.7, "writing the plates");
  StagedFolder staged(outputFolder, kMarker, "PlateDesign");
  const fs::path staging(staged.path());
  {
    const plates::Clustering& chosen = result.clusterings[result.chosen];
    std::string clusters = "id,cluster\n";
    std::string fits = "id,cluster,E50,E90,E100,within_1mm,within_2mm\n";
    for (int i = 0; i < ns; ++i)
    {
      const plates::SubjectFit& f = chosen.fits[i];
      clusters += model.ids[i] + "," + std::to_string(chosen.cluster[i] + 1) + "\n";
      fits += model.ids[i] + "," + std::to_string(chosen.cluster[i] + 1) + "," + csvNumber(f.e50) +
              "," + csvNumber(f.e90) + "," + csvNumber(f.e100) + "," + csvNumber(f.within1mm) +
              "," + csvNumber(f.within2mm) + "\n";
    }
    writeText((staging / "clusters.csv").string(), clusters);
    writeText((staging / "subject-fit.csv").string(), fits);
    // The leave-one-out columns are empty where no plate set without the subject has that many
    // plates (n_t = n).
    const auto looRow = [&](int plates) -> const plates::LeaveOneOutFit*
    {
      for (const plates::LeaveOneOutFit& row : result.leaveOneOut)
      {
        if (row.plates == plates)
        {
          return &row;
        }
      }
      return nullptr;
    };
    std::string table = "plates,objective_mm2,E50,E90,E100,LOO_E50,LOO_E90,LOO_E100\n";
    for (const plates::Clustering& c : result.clusterings)
    {
      const plates::LeaveOneOutFit* l = looRow(c.plates);
      table += std::to_string(c.plates) + "," + csvNumber(c.objective) + "," + csvNumber(c.e50) +
               "," + csvNumber(c.e90) + "," + csvNumber(c.e100) + "," +
               (l ? csvNumber(l->e50) + "," + csvNumber(l->e90) + "," + csvNumber(l->e100)
                  : std::string(",,")) +
               "\n";
    }
    writeText((staging / "fit.csv").string(), table);

    vtkNew<vtkAppendPolyData> all;
    std::vector<TriangleMesh> templates;
    for (int k = 0; k < chosen.plates; ++k)
    {
      const TriangleMesh plate = patchMesh(chosen.centres[k], faces);
      templates.push_back(plate);
      vtkSmartPointer<vtkPolyData> poly = withPlateId(plate, k + 1);
      writeSurface(poly, (staging / ("plate-" + std::to_string(k + 1) + ".vtp")).string());
      all->AddInputData(poly);
      const TriangleMesh solid = plates::solidPlate(plate, settings.gap, settings.thickness);
      writeSurface(toPolyData(solid),
                   (staging / ("solid-" + std::to_string(k + 1) + ".stl")).string());
    }
    all->Update();
    result.plateSet = vtkSmartPointer<vtkPolyData>::New();
    result.plateSet->DeepCopy(all->GetOutput());
    writeSurface(result.plateSet, (staging / "plates.vtp").string());
    lap("writing the plates");

    std::vector<std::string> pictures, failedPictures;
    // Each picture in a child process: a renderer that aborts loses that picture, never the
    // plates and tables written above.
    const auto drawPicture = [&](const std::string& name, const std::function<void()>& draw)
    {
      const std::string why = drawInChildProcess(draw);
      (why.empty() ? pictures : failedPictures).push_back(why.empty() ? name : name + ": " + why);
    };
    if (settings.pictures)
    {
      say(0.8, "drawing the pictures");
      std::vector<double> nt, e50, e90, e100;
      for (const plates::Clustering& c : result.clusterings)
      {
        nt.push_back(c.plates);
        e50.push_back(c.e50);
        e90.push_back(c.e90);
        e100.push_back(c.e100);
      }
      drawPicture("fit-errors.png",
                  [&]
                  {
                    renderLineChart({{"E50 (median)", nt, e50, {0, 114, 178}, true, true},
                                     {"E90", nt, e90, {0, 158, 115}, true, true},
                                     {"E100 (largest)", nt, e100, {213, 94, 0}, false, true}},
                                    "Fitting error of the plate sets", "number of plates",
                                    "error (mm)", 900, 600, (staging / "fit-errors.png").string());
                  });
      // Each plate on the mean of its own cluster (the bone it was made for), just outside it,
      // in its colour, side by side.
      std::vector<SurfacePanel> panels;
      const double pictureGap = std::max(settings.gap, 0.3);
      for (int k = 0; k < chosen.plates; ++k)
      {
        std::vector<int> members;
        for (int i = 0; i < ns; ++i)
        {
          if (chosen.cluster[i] == k)
          {
            members.push_back(i);
          }
        }
        const PlateOnBone shown =
            plateOnClusterMean(model, members, result.region, faces, chosen.centres[k], pictureGap);
        const TriangleMesh solid =
            plates::solidPlate(shown.plate, 0.0, std::max(0.8, 0.5 * settings.thickness));
        vtkNew<vtkAppendPolyData> both;
        both->AddInputData(colouredCopy(toPolyData(shown.bone), {225, 220, 205}));
        both->AddInputData(colouredCopy(toPolyData(solid), paletteColour(k)));
        both->Update();
        SurfacePanel panel;
        panel.surface = both->GetOutput();
        panel.cellArray = "Colour";
        panel.directColours = true;
        panel.title = "plate " + std::to_string(k + 1) + " on its " +
                      std::to_string(members.size()) +
                      (members.size() == 1 ? " subject" : " subjects' mean");
        panels.push_back(panel);
      }
      const Eigen::Vector3d axis = principalAxes(model.mean).axes.col(0);
      Eigen::Vector3d normal = Eigen::Vector3d::Zero();
      const TriangleMesh region = patchMesh(frame, faces);
      for (int f = 0; f < region.faceCount(); ++f)
      {
        const Eigen::Vector3d a = region.V.row(region.F(f, 0)), b = region.V.row(region.F(f, 1)),
                              c = region.V.row(region.F(f, 2));
        normal += (b - a).cross(c - a);
      }
      normal -= normal.dot(axis) * axis;
      if (normal.norm() < 1e-9)
      {
        normal = principalAxes(model.mean).axes.col(1);
      }
      normal.normalize();
      const Eigen::Vector3d across = axis.cross(normal);
      // Facing the region with the bone's long axis across the picture, and half-way round to
      // its side (a view from the side shows a plate edge-on), so that its curvature shows.
      SurfaceCamera facing, side;
      facing.direction = {-normal(0), -normal(1), -normal(2)};
      facing.up = {across(0), across(1), across(2)};
      const Eigen::Vector3d oblique = (-normal + across).normalized();
      const Eigen::Vector3d obliqueUp = oblique.cross(axis).normalized();
      side.direction = {oblique(0), oblique(1), oblique(2)};
      side.up = {obliqueUp(0), obliqueUp(1), obliqueUp(2)};
      const int width = std::min(2400, 400 * chosen.plates);
      drawPicture("plates-facing.png",
                  [&] {
                    renderSurfacePanels(panels, width, 420,
                                        (staging / "plates-facing.png").string(), facing);
                  });
      drawPicture("plates-side.png",
                  [&] {
                    renderSurfacePanels(panels, width, 420, (staging / "plates-side.png").string(),
                                        side);
                  });
      const int modes = std::min<int>(5, static_cast<int>(model.coefficients.cols()));
      if (modes >= 2)
      {
        std::vector<PointGroup> groups(chosen.plates);
        for (int k = 0; k < chosen.plates; ++k)
        {
          groups[k].name = "plate " + std::to_string(k + 1);
          groups[k].colour = paletteColour(k);
        }
        for (int i = 0; i < ns; ++i)
        {
          std::vector<double> b(modes);
          for (int j = 0; j < modes; ++j)
          {
            b[j] = model.coefficients(i, j);
          }
          groups[chosen.cluster[i]].points.push_back(b);
        }
        std::vector<std::string> axes;
        for (int j = 0; j < modes; ++j)
        {
          axes.push_back("mode " + std::to_string(j + 1) + " (SD)");
        }
        drawPicture("clusters-shape-space.png",
                    [&]
                    {
                      renderPairPlots(groups, axes, "Clusters in the shape space", 1100, 1100,
                                      (staging / "clusters-shape-space.png").string());
                    });
      }
      lap("drawing the pictures");
    }

    // Summary and index.
    nlohmann::json summary = {{"module", "PlateDesign"},
                              {"modelFolder", modelFolder},
                              {"subjects", ns},
                              {"regionLandmarks", nv},
                              {"regionTriangles", faces.rows()},
                              {"plates", settings.plates},
                              {"maxPlates", cs.maxPlates},
                              {"restarts", settings.restarts},
                              {"seed", settings.seed},
                              {"thickness", settings.thickness},
                              {"gap", settings.gap},
                              {"picturesNotDrawn", failedPictures},
                              {"side", "right: the model's left subjects were mirrored into "
                                       "right ones, so the plates are right-side plates; "
                                       "mirror them (x -> -x) for a left bone"},
                              {"command", commandLine}};
    const ModelOrientation orientation = modelOrientation(model);
    summary["parameterDomain"] = {{"angle", "radians from 0 to 2 pi; " + orientation.angleZero},
                                  {"axial", "fraction of the length from 0 to 1; " +
                                                orientation.bottomEnd + ", " + orientation.topEnd}};
    nlohmann::json looJson = nlohmann::json::array();
    for (const plates::LeaveOneOutFit& row : result.leaveOneOut)
    {
      looJson.push_back(
          {{"plates", row.plates}, {"E50", row.e50}, {"E90", row.e90}, {"E100", row.e100}});
    }
    summary["leaveOneOut"] = looJson;
    result.picturesNotDrawn = failedPictures;
    if (settings.region.box)
    {
      summary["regionBox"] = *settings.region.box;
    }
    if (!settings.region.mask.empty())
    {
      summary["regionMask"] = settings.region.mask;
    }
    if (!settings.region.curvePath.empty())
    {
      summary["regionCurve"] = settings.region.curvePath;
    }
    nlohmann::json timing = nlohmann::json::object();
    for (const auto& [stage, s] : times)
    {
      timing[stage] = s;
    }
    summary["times"] = timing;
    writeText((staging / "summary.json").string(), summary.dump(2) + "\n");

    std::ostringstream html;
    html << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>PlateDesign</title>"
         << "<style>body{font-family:sans-serif;max-width:1100px;margin:2em auto}"
         << "table{border-collapse:collapse}td,th{border:1px solid #bbb;padding:3px 8px;"
         << "text-align:right}img{max-width:100%}</style></head><body>\n"
         << "<h1>Fixation plates for " << ns << " subjects</h1>\n"
         << "<p>Model: <code>" << htmlEscaped(modelFolder) << "</code>; region of contact: " << nv
         << " landmarks of the mean; " << settings.plates << " plates, " << settings.thickness
         << " mm thick, " << settings.gap << " mm from the bone. Errors E<sub>q</sub> are the "
         << "q-th percentile of the distances between a subject's region and its plate after a "
         << "rigid alignment, averaged over the subjects (mm): in-sample, against the plate "
         << "each subject helped to design, and leave-one-out (LOO), each subject against the "
         << "nearest plate of the set designed without it, which is what a new patient gets."
         << "</p>\n<p><b>Right-side plates.</b> The model's left subjects were mirrored into "
         << "right ones, so the templates and solids are for right bones; mirror them (x &rarr; "
         << "&minus;x) for a left one.</p>\n"
         << "<p>The region's box is given on the model's flat map: the angle in radians ("
         << htmlEscaped(modelOrientation(model).angleZero) << " on the mean), the axial position "
         << "as a fraction of the length (" << htmlEscaped(modelOrientation(model).bottomEnd)
         << ", " << htmlEscaped(modelOrientation(model).topEnd) << "); the analysis report's "
         << "flat maps show these axes.</p>\n";
    if (!commandLine.empty())
    {
      html << "<p>Command: <code>" << htmlEscaped(commandLine) << "</code></p>\n";
    }
    for (const std::string& p : pictures)
    {
      html << "<p><img src=\"" << p << "\" alt=\"" << p << "\"></p>\n";
    }
    for (const std::string& f : failedPictures)
    {
      html << "<p>Not drawn: " << htmlEscaped(f) << "</p>\n";
    }
    html << "<h2>Fit per number of plates (<a href=\"fit.csv\">fit.csv</a>)</h2>\n<table>"
         << "<tr><th>plates</th><th>objective (mm&sup2;)</th><th>E50</th><th>E90</th>"
         << "<th>E100</th><th>LOO E50</th><th>LOO E90</th><th>LOO E100</th></tr>\n";
    for (const plates::Clustering& c : result.clusterings)
    {
      const plates::LeaveOneOutFit* l = looRow(c.plates);
      html << "<tr><td>" << c.plates << "</td><td>" << fixedNumber(c.objective) << "</td><td>"
           << fixedNumber(c.e50, 3) << "</td><td>" << fixedNumber(c.e90, 3) << "</td><td>"
           << fixedNumber(c.e100, 3) << "</td><td>" << (l ? fixedNumber(l->e50, 3) : "")
           << "</td><td>" << (l ? fixedNumber(l->e90, 3) : "") << "</td><td>"
           << (l ? fixedNumber(l->e100, 3) : "") << "</td></tr>\n";
    }
    html << "</table>\n<h2>Subjects (<a href=\"clusters.csv\">clusters.csv</a>, "
         << "<a href=\"subject-fit.csv\">subject-fit.csv</a>)</h2>\n<table><tr><th>id</th>"
         << "<th>plate</th><th>E50</th><th>E90</th><th>E100</th><th>within 1 mm</th>"
         << "<th>within 2 mm</th></tr>\n";
    for (int i = 0; i < ns; ++i)
    {
      const plates::SubjectFit& f = chosen.fits[i];
      html << "<tr><td>" << htmlEscaped(model.ids[i]) << "</td><td>" << chosen.cluster[i] + 1
           << "</td><td>" << fixedNumber(f.e50, 3) << "</td><td>" << fixedNumber(f.e90, 3)
           << "</td><td>" << fixedNumber(f.e100, 3) << "</td><td>"
           << fixedNumber(100.0 * f.within1mm, 1) << " %</td><td>"
           << fixedNumber(100.0 * f.within2mm, 1) << " %</td></tr>\n";
    }
    html << "</table>\n<h2>Files</h2><ul>";
    for (int k = 1; k <= settings.plates; ++k)
    {
      html << "<li><a href=\"plate-" << k << ".vtp\">plate-" << k << ".vtp</a> (template), "
           << "<a href=\"solid-" << k << ".stl\">solid-" << k << ".stl</a> (printable, mm)</li>";
    }
    html << "<li><a href=\"plates.vtp\">plates.vtp</a> (all templates, cell array PlateId)</li>"
         << "</ul></body></html>\n";
    writeText((staging / "index.html").string(), html.str());

    // Into place: the previous folder (empty or ours) goes only once the new one is complete.
    if (settings.keepGoing && !settings.keepGoing())
    {
      throw CancelledError("the plate design was cancelled");
    }
    staged.commit();
  }
  lap("finishing");
  std::ostringstream report;
  const plates::Clustering& chosen = result.clusterings[result.chosen];
  report << "Region of contact: " << nv << " landmarks, " << faces.rows() << " triangles of the "
         << "mean; " << ns << " subjects\n";
  report << "  plates  objective mm^2      E50      E90     E100  LOO E50  LOO E90 LOO E100\n";
  for (const plates::Clustering& c : result.clusterings)
  {
    const plates::LeaveOneOutFit* l = nullptr;
    for (const plates::LeaveOneOutFit& row : result.leaveOneOut)
    {
      l = row.plates == c.plates ? &row : l;
    }
    report << "  " << std::setw(6) << c.plates << "  " << std::setw(14) << fixedNumber(c.objective)
           << "  " << std::setw(7) << fixedNumber(c.e50, 3) << "  " << std::setw(7)
           << fixedNumber(c.e90, 3) << "  " << std::setw(7) << fixedNumber(c.e100, 3);
    if (l)
    {
      report << "  " << std::setw(7) << fixedNumber(l->e50, 3) << "  " << std::setw(7)
             << fixedNumber(l->e90, 3) << "  " << std::setw(7) << fixedNumber(l->e100, 3);
    }
    else
    {
      report << "  " << std::setw(25) << "";
    }
    report << (c.plates == settings.plates ? "  <- chosen" : "") << "\n";
  }
  {
    const ModelOrientation o = modelOrientation(model);
    report << "Parameter domain of the region: angle " << o.angleZero << "; " << o.bottomEnd << ", "
           << o.topEnd << "\n";
  }
  report << "  (E: in-sample; LOO: each subject against the plates designed without it)\n"
         << "Plates are for right bones (the model's left subjects were mirrored): mirror them "
         << "for a left one\n";
  double within1 = 0.0, within2 = 0.0;
  for (const plates::SubjectFit& f : chosen.fits)
  {
    within1 += f.within1mm / ns;
    within2 += f.within2mm / ns;
  }
  report << "With " << settings.plates << " plates, on average " << fixedNumber(100.0 * within1, 1)
         << " % of a subject's region lies within 1 mm of its plate and "
         << fixedNumber(100.0 * within2, 1) << " % within 2 mm\n";
  for (const std::string& f : result.picturesNotDrawn)
  {
    report << "Picture not drawn: " << f << " (the plates and tables are written)\n";
  }
  report << "Stage times:";
  for (size_t i = 0; i < times.size(); ++i)
  {
    report << (i ? ", " : " ") << times[i].first << " " << fixedNumber(times[i].second, 2) << " s";
  }
  report << "\n";
  result.report = report.str();
  say(1.0, "done");
  return result;
}

} // namespace tubular::platedesign
