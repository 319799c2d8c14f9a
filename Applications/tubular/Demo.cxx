#include "Demo.h"

#include "Core/Errors.h"
#include "IO/ImageConversion.h"
#include "IO/ImageIO.h"
#include "IO/MarkupsIO.h"
#include "IO/MeshConversion.h"
#include "IO/MeshIO.h"
#include "IO/PhantomFiles.h"
#include "Phantoms/CTPhantoms.h"
#include "Phantoms/TubePhantoms.h"
#include "Rendering/DisplayCheck.h"
#include "Rendering/DissectionRenderer.h"
#include "Rendering/ParameterizationDisplay.h"
#include "Rendering/SliceRenderer.h"
#include "Rendering/SurfaceRenderer.h"
#include "Scene/ArrayNames.h"
#include "Scene/vtkTubularMarkupsNode.h"
#include "Scene/vtkTubularModelNode.h"
#include "Scene/vtkTubularParameterNode.h"
#include "Scene/vtkTubularScene.h"
#include "Scene/vtkTubularShapeModelNode.h"
#include "Scene/vtkTubularVolumeNode.h"
#include "vtkColonRegistrationLogic.h"
#include "vtkCylParamLogic.h"
#include "vtkPlateDesignLogic.h"
#include "vtkTubularSSMAnalysisLogic.h"
#include "vtkTubularSSMLogic.h"
#include "vtkTubularSegmentationLogic.h"
#include "vtkVirtualDissectionLogic.h"

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkImageData.h>
#include <vtkIntArray.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <ostream>
#include <sstream>
#include <sys/stat.h>
#include <vector>

namespace
{

struct DemoRow
{
  std::string shape;
  std::string method;
  int vertices = 0;
  double length = 0.0;
  double dirichlet = 0.0, stretch = 0.0, area = 0.0, angle = 0.0;
  int flipped = 0;
  double seconds = 0.0;
  vtkSmartPointer<vtkPolyData> parameterized;
};

struct DemoCase
{
  std::string name;        // file stem
  std::string description; // for people
  vtkSmartPointer<vtkPolyData> surface;
};

std::string fixed(double value, int digits)
{
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << value;
  return out.str();
}

bool makeFolder(const std::string& folder)
{
  struct stat info;
  if (::stat(folder.c_str(), &info) == 0)
  {
    return S_ISDIR(info.st_mode);
  }
  return ::mkdir(folder.c_str(), 0755) == 0;
}

// Parameterizes one case with one method, writes its models and figure, returns its row.
DemoRow runCase(vtkTubularScene* scene, const DemoCase& demo, const std::string& method,
                const std::string& folder, std::ostream& out, std::vector<std::string>& figures)
{
  vtkNew<vtkTubularModelNode> input;
  input->SetName(demo.name.c_str());
  input->SetAndObservePolyData(demo.surface);
  scene->AddNode(input);
  vtkNew<vtkTubularParameterNode> parameters;
  vtkNew<vtkCylParamLogic> logic;
  logic->SetDefaultParameters(parameters);
  parameters->SetParameter(vtkCylParamLogic::MethodParameter, method.c_str());
  scene->AddNode(parameters);
  vtkNew<vtkTubularModelNode> output, display;
  scene->AddNode(output);
  scene->AddNode(display);

  const auto start = std::chrono::steady_clock::now();
  if (!logic->Parameterize(input, parameters, output, display))
  {
    throw std::runtime_error(logic->GetErrorMessage());
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::string stem = folder + "/" + demo.name + "-" + method;
  tubular::writeSurface(output->GetPolyData(), stem + ".vtp");
  tubular::writeSurface(display->GetPolyData(), stem + "-display.vtp");

  tubular::SurfacePanel lines;
  lines.surface = display->GetPolyData();
  lines.isoLines = true;
  lines.title = demo.description + ", " + method + " map: iso-parametric lines";
  tubular::SurfacePanel area;
  area.surface = output->GetPolyData();
  area.cellArray = tubular::arrays::DistortionArea;
  area.colorBarTitle = "area distortion";
  area.logScale = true;
  area.range = {1.0, 4.0};
  area.title = "area distortion (1 = none)";
  tubular::SurfacePanel angle;
  angle.surface = output->GetPolyData();
  angle.cellArray = tubular::arrays::DistortionAngle;
  angle.colorBarTitle = "angle distortion";
  angle.range = {1.0, 1.1};
  angle.title = "angle distortion (1 = conformal)";
  tubular::renderSurfacePanels({lines, area, angle}, 2400, 900, stem + ".png");
  figures.push_back(demo.name + "-" + method + ".png");

  DemoRow row;
  row.shape = demo.name;
  row.method = method;
  row.vertices = static_cast<int>(output->GetPolyData()->GetNumberOfPoints());
  row.length = logic->GetCylinderLength();
  row.dirichlet = logic->GetDistortionDirichlet();
  row.stretch = logic->GetDistortionStretch();
  row.area = logic->GetDistortionArea();
  row.angle = logic->GetDistortionAngle();
  row.flipped = logic->GetNumberOfFlippedTriangles();
  row.seconds = seconds;
  row.parameterized = output->GetPolyData();
  out << "  " << std::left << std::setw(10) << demo.name << std::setw(10) << method << std::right
      << std::setw(8) << row.vertices << std::setw(10) << fixed(row.length, 3) << std::setw(10)
      << fixed(row.dirichlet, 4) << std::setw(10) << fixed(row.stretch, 4) << std::setw(10)
      << fixed(row.area, 4) << std::setw(10) << fixed(row.angle, 4) << std::setw(8) << row.flipped
      << std::setw(9) << fixed(row.seconds, 2) << std::endl;
  return row;
}

// The virtual dissection of the colon with both maps side by side, a centreline, and the view
// from the centreline at the first finger-like polyp.
void dissect(vtkTubularScene* scene, const DemoRow& stretch, const DemoRow& conformal,
             const std::vector<tubular::phantoms::Polyp>& polyps, const std::string& folder,
             std::ostream& out, std::vector<std::string>& figures)
{
  vtkNew<vtkVirtualDissectionLogic> logic;
  vtkNew<vtkTubularParameterNode> parameters;
  logic->SetDefaultParameters(parameters);
  parameters->SetParameter(vtkVirtualDissectionLogic::MethodParameter, "none");
  std::vector<tubular::FlatPanel> panels;
  double length = 0.0;
  vtkSmartPointer<vtkTubularModelNode> stretchFlat;
  vtkSmartPointer<vtkTubularMarkupsNode> stretchCentreline;
  for (const DemoRow* row : {&stretch, &conformal})
  {
    vtkNew<vtkTubularModelNode> input, flat;
    vtkNew<vtkTubularMarkupsNode> centreline;
    input->SetName(("colon-" + row->method).c_str());
    input->SetAndObservePolyData(row->parameterized);
    centreline->SetName("Centreline");
    for (vtkTubularNode* node :
         {static_cast<vtkTubularNode*>(input.Get()), static_cast<vtkTubularNode*>(flat.Get()),
          static_cast<vtkTubularNode*>(centreline.Get())})
    {
      scene->AddNode(node);
    }
    const auto start = std::chrono::steady_clock::now();
    if (!logic->Unfold(input, parameters, flat, centreline))
    {
      throw std::runtime_error(logic->GetErrorMessage());
    }
    out << "  unfolded the " << row->method << " map in "
        << fixed(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 2)
        << " s" << std::endl;
    tubular::writeSurface(flat->GetPolyData(), folder + "/colon-" + row->method + "-flat.vtp");
    length = std::max(length, logic->GetCylinderLength());
    tubular::FlatPanel shaded, area;
    shaded.flat = area.flat = flat->GetPolyData();
    shaded.title = row->method;
    area.title = row->method + ": area";
    area.overlay = tubular::arrays::DistortionArea;
    area.colorBarTitle = "area distortion";
    area.range = {1.0, 4.0};
    area.logScale = true;
    panels.push_back(shaded);
    panels.push_back(area);
    if (row == &stretch)
    {
      tubular::writeMarkups(centreline, folder + "/colon-centreline.mrk.json");
      stretchFlat = flat.Get();
      stretchCentreline = centreline.Get();
    }
  }
  const int panelWidth = 200;
  const int panelHeight = static_cast<int>(panelWidth * length / tubular::kTwoPi * 1.04) + 30;
  tubular::renderFlatViews(panels, panelWidth, panelHeight, folder + "/colon-dissection.png");
  figures.push_back("colon-dissection.png");

  // The camera at the first finger-like polyp: the centroid of its faces on the surface.
  vtkPolyData* flat = stretchFlat->GetPolyData();
  vtkDataArray* labels = flat->GetCellData()->GetArray("PolypLabel");
  vtkDataArray* surface = flat->GetPointData()->GetArray(tubular::arrays::SurfacePosition);
  int finger = 0;
  while (finger < static_cast<int>(polyps.size()) &&
         polyps[finger].kind != tubular::phantoms::Polyp::Kind::Pedunculated)
  {
    ++finger;
  }
  double centre[3] = {0.0, 0.0, 0.0};
  int count = 0;
  for (vtkIdType f = 0; labels && f < flat->GetNumberOfPolys(); ++f)
  {
    if (static_cast<int>(labels->GetComponent(f, 0)) == finger + 1)
    {
      vtkIdType size;
      const vtkIdType* ids;
      flat->GetCellPoints(f, size, ids);
      for (int k = 0; k < 3; ++k)
      {
        centre[k] += surface->GetComponent(ids[0], k);
      }
      ++count;
    }
  }
  if (count > 0)
  {
    for (double& c : centre)
    {
      c /= count;
    }
    if (logic->QueryPoint(stretchFlat, stretchCentreline, panelWidth, 0, centre) &&
        logic->RenderCameraView(stretchFlat, 800, 600, (folder + "/colon-polyp-view.png").c_str()))
    {
      figures.push_back("colon-polyp-view.png");
    }
  }
}

// Index of the slice along IJK `axis` through the RAS point `p`.
int sliceThrough(vtkMatrix4x4* ijkToRas, const Eigen::Vector3d& p, int axis)
{
  vtkNew<vtkMatrix4x4> rasToIjk;
  vtkMatrix4x4::Invert(ijkToRas, rasToIjk);
  const double ras[4] = {p.x(), p.y(), p.z(), 1.0};
  double ijk[4];
  rasToIjk->MultiplyPoint(ras, ijk);
  return static_cast<int>(std::lround(ijk[axis]));
}

// A CT colonography phantom segmented into an opened colon surface: the volume, the surface,
// slices with the surface's outline and a 3D view. Returns the surface for parameterization.
vtkSmartPointer<vtkPolyData> segmentCT(vtkTubularScene* scene, const std::string& folder,
                                       std::ostream& out, std::vector<std::string>& figures)
{
  tubular::phantoms::CTColonSpec spec;
  spec.size = {320, 320, 332};
  spec.colonLength = 600.0;
  spec.radius = 14.0;
  spec.gasPockets = 4;
  const tubular::phantoms::CTColonPhantom phantom = tubular::phantoms::ctColonPhantom(spec);
  vtkNew<vtkTubularVolumeNode> volume;
  volume->SetName("ct-colon");
  vtkNew<vtkMatrix4x4> ijkToRas;
  volume->SetAndObserveImageData(tubular::toImageData(phantom.image, ijkToRas));
  volume->SetIJKToRASMatrix(ijkToRas);
  scene->AddNode(volume);
  tubular::writeImage(volume->GetImageData(), ijkToRas, folder + "/ct-colon.nrrd");
  out << "  CT phantom " << spec.size[0] << " x " << spec.size[1] << " x " << spec.size[2]
      << " voxels of " << spec.spacing[0] << " x " << spec.spacing[1] << " x " << spec.spacing[2]
      << " mm: ct-colon.nrrd" << std::endl;

  vtkNew<vtkTubularSegmentationLogic> logic;
  vtkNew<vtkTubularParameterNode> parameters;
  logic->SetDefaultParameters(parameters, "colon");
  parameters->SetParameter(vtkTubularSegmentationLogic::TargetTrianglesParameter, "60000");
  scene->AddNode(parameters);
  vtkNew<vtkTubularModelNode> surface;
  surface->SetName("ct-colon-surface");
  scene->AddNode(surface);
  if (!logic->Segment(volume, parameters, surface))
  {
    throw std::runtime_error(logic->GetErrorMessage());
  }
  std::istringstream report(logic->GetReport());
  for (std::string line; std::getline(report, line);)
  {
    out << "  " << line << std::endl;
  }
  tubular::writeSurface(surface->GetPolyData(), folder + "/ct-colon-surface.vtp");

  // Slices through two polyps, with the wall found by the segmentation in red.
  std::vector<tubular::SlicePanel> slices;
  const std::array<std::pair<int, const char*>, 2> views = {{{1, "coronal"}, {2, "axial"}}};
  for (size_t v = 0; v < views.size(); ++v)
  {
    tubular::SlicePanel panel;
    panel.image = volume->GetImageData();
    panel.ijkToRas = ijkToRas;
    panel.axis = views[v].first;
    panel.index =
        sliceThrough(ijkToRas, phantom.polypCentres[v % phantom.polypCentres.size()], panel.axis);
    panel.outline = surface->GetPolyData();
    panel.title = std::string(views[v].second) + " slice " + std::to_string(panel.index) +
                  " with the segmented wall";
    slices.push_back(panel);
  }
  tubular::renderSlicePanels(slices, 1600, 800, folder + "/ct-colon-slices.png");
  figures.push_back("ct-colon-slices.png");
  tubular::SurfacePanel view;
  view.surface = surface->GetPolyData();
  view.title = "colon lumen segmented from CT, opened at both ends";
  tubular::renderSurfacePanels({view}, 900, 900, folder + "/ct-colon-surface.png");
  figures.push_back("ct-colon-surface.png");
  return surface->GetPolyData();
}

// The researcher's path: a folder of clavicle-like label maps (left and right bones of two
// groups), a shape model with optimized correspondence, and mean +- 3 SD of its first modes.
// Prone-supine registration: two scans of one phantom colon (the prone on another centreline,
// stretched, twisted, rolled, turned over, from its other end); the supine's polyps found on the
// prone and compared with where the prone's own lie.
void registration(const std::string& folder, std::ostream& out, std::vector<std::string>& figures)
{
  const std::string scans = folder + "/supine-prone";
  tubular::writeSupineProneScans(scans, 42000);
  vtkNew<vtkTubularScene> scene;
  vtkTubularModelNode* supine = scene->AddModelFromFile((scans + "/supine.vtk").c_str());
  vtkTubularModelNode* prone = scene->AddModelFromFile((scans + "/prone.vtk").c_str());
  vtkTubularMarkupsNode* polyps =
      scene->AddMarkupsFromFile((scans + "/supine-polyps.mrk.json").c_str());
  vtkTubularMarkupsNode* truth =
      scene->AddMarkupsFromFile((scans + "/prone-polyps.mrk.json").c_str());
  if (!supine || !prone || !polyps || !truth)
  {
    throw tubular::SolverError(std::string("the supine-prone phantom: ") +
                               scene->GetErrorMessage());
  }
  vtkNew<vtkColonRegistrationLogic> logic;
  vtkNew<vtkTubularParameterNode> parameters;
  logic->SetDefaultParameters(parameters);
  vtkNew<vtkTubularMarkupsNode> found;
  const auto start = std::chrono::steady_clock::now();
  if (!logic->RegisterColons(supine, prone, parameters, polyps, found))
  {
    throw tubular::SolverError(logic->GetErrorMessage());
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  tubular::writeMarkups(found, scans + "/supine-polyps-on-prone.mrk.json");
  if (logic->WriteImage((folder + "/registration.png").c_str()))
  {
    figures.push_back("registration.png");
  }
  std::vector<double> errors;
  for (int k = 0; k < found->GetNumberOfControlPoints(); ++k)
  {
    double p[3], q[3];
    found->GetNthControlPointPosition(k, p);
    truth->GetNthControlPointPosition(k, q);
    errors.push_back(std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                               (p[2] - q[2]) * (p[2] - q[2])));
  }
  std::sort(errors.begin(), errors.end());
  out << "  " << logic->GetReport();
  if (!errors.empty())
  {
    out << "  the supine's " << errors.size() << " polyps found on the prone: median error "
        << fixed(errors[errors.size() / 2], 2) << " mm, worst " << fixed(errors.back(), 2)
        << " mm (both parameterizations and the registration in " << fixed(seconds, 1) << " s)"
        << std::endl;
  }
  out << "  the scans, their polyps and the polyps found: " << scans << "/" << std::endl;
}

std::string shapeModel(const std::string& folder, std::ostream& out,
                       std::vector<std::string>& figures)
{
  const std::string population = folder + "/clavicles";
  const std::string modelFolder = folder + "/clavicle-model";
  tubular::writeClaviclePopulation(population, 12, 1.0);
  out << "  wrote 12 clavicle-like label maps (3 modes: length, S-bend, thickness; left and right "
         "bones) and subjects.csv to "
      << population << "/" << std::endl;
  vtkNew<vtkTubularSSMLogic> logic;
  vtkNew<vtkTubularParameterNode> parameters;
  logic->SetDefaultParameters(parameters);
  vtkNew<vtkTubularShapeModelNode> model;
  if (!logic->BuildModel(population.c_str(), "", parameters, modelFolder.c_str(), model))
  {
    throw tubular::Error(logic->GetErrorMessage());
  }
  std::istringstream report(logic->GetReport());
  std::string line;
  while (std::getline(report, line))
  {
    out << "  " << line << std::endl;
  }
  vtkPolyData* mean = model->GetPolyData();
  vtkDataArray* variances = mean->GetFieldData()->GetArray(tubular::arrays::Variances);
  const int modes =
      std::min<int>(3, variances ? static_cast<int>(variances->GetNumberOfTuples()) : 0);
  tubular::SurfaceCamera camera;
  camera.direction = {0.0, 0.0, -1.0}; // down the third principal axis: the S-bend in view
  camera.up = {0.0, 1.0, 0.0};
  for (int m = 1; m <= modes; ++m)
  {
    vtkDataArray* mode = mean->GetPointData()->GetArray(("Mode" + std::to_string(m)).c_str());
    std::vector<tubular::SurfacePanel> panels;
    for (double sd : {-3.0, 0.0, 3.0})
    {
      vtkNew<vtkPolyData> instance;
      instance->DeepCopy(mean);
      for (vtkIdType k = 0; k < instance->GetNumberOfPoints(); ++k)
      {
        double p[3], d[3];
        mean->GetPoint(k, p);
        mode->GetTuple(k, d);
        instance->GetPoints()->SetPoint(k, p[0] + sd * d[0], p[1] + sd * d[1], p[2] + sd * d[2]);
      }
      tubular::SurfacePanel panel;
      panel.surface = tubular::texturedDisplayCopy(instance);
      panel.isoLines = true;
      panel.title =
          sd == 0.0 ? "mean" : "mode " + std::to_string(m) + (sd < 0 ? " -3 SD" : " +3 SD");
      panels.push_back(panel);
    }
    const std::string name = "clavicle-mode-" + std::to_string(m) + ".png";
    tubular::renderSurfacePanels(panels, 2400, 560, folder + "/" + name, camera);
    figures.push_back(name);
  }
  return modelFolder;
}

// The report on the clavicle-like model: quality, shape space, female vs male.
void analysis(const std::string& folder, const std::string& modelFolder, std::ostream& out,
              std::vector<std::string>& figures)
{
  const std::string reportFolder = folder + "/clavicle-analysis";
  vtkNew<vtkTubularSSMAnalysisLogic> logic;
  vtkNew<vtkTubularParameterNode> parameters;
  logic->SetDefaultParameters(parameters);
  if (!logic->Analyze(modelFolder.c_str(), "", parameters, reportFolder.c_str()))
  {
    throw tubular::Error(logic->GetErrorMessage());
  }
  std::istringstream report(logic->GetReport());
  std::string line;
  while (std::getline(report, line))
  {
    out << "  " << line << std::endl;
  }
  out << "  the report: " << reportFolder << "/index.html" << std::endl;
  for (const char* picture : {"quality.png", "shape-space.png", "pvalues-female-vs-male.png"})
  {
    figures.push_back(std::string("clavicle-analysis/") + picture);
  }
}

// Plates for the clavicle-like population: a strip over the middle of the bone as the region of
// contact, 4 plates (as in the thesis), the fit for 1 to 12 plates.
void plates(const std::string& folder, const std::string& modelFolder, std::ostream& out,
            std::vector<std::string>& figures)
{
  const std::string platesFolder = folder + "/clavicle-plates";
  vtkNew<vtkPlateDesignLogic> logic;
  vtkNew<vtkTubularParameterNode> parameters;
  logic->SetDefaultParameters(parameters);
  parameters->SetParameter(vtkPlateDesignLogic::RegionBoxParameter, "0.4,1.9,0.3,0.7");
  parameters->SetParameter(vtkPlateDesignLogic::MaxPlatesParameter, "12");
  if (!logic->DesignPlates(modelFolder.c_str(), parameters, platesFolder.c_str()))
  {
    throw tubular::Error(logic->GetErrorMessage());
  }
  std::istringstream report(logic->GetReport());
  std::string line;
  while (std::getline(report, line))
  {
    if (line.rfind("Stage times", 0) != 0)
    {
      out << "  " << line << std::endl;
    }
  }
  out << "  the plates: " << platesFolder
      << "/ (clusters.csv, fit.csv, plate-k.vtp templates, solid-k.stl to print, index.html)"
      << std::endl;
  for (const char* picture : {"fit-errors.png", "plates-facing.png", "clusters-shape-space.png"})
  {
    figures.push_back(std::string("clavicle-plates/") + picture);
  }
}

void writeSummary(const std::vector<DemoRow>& rows, const std::vector<std::string>& figures,
                  const std::string& folder)
{
  std::ofstream text(folder + "/summary.txt");
  text << "shape,method,vertices,h,dirichlet,stretch,area,angle,flipped,seconds\n";
  for (const DemoRow& r : rows)
  {
    text << r.shape << "," << r.method << "," << r.vertices << "," << r.length << "," << r.dirichlet
         << "," << r.stretch << "," << r.area << "," << r.angle << "," << r.flipped << ","
         << r.seconds << "\n";
  }
  std::ofstream html(folder + "/index.html");
  html << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>TubularShape demo</title>"
       << "<style>body{font-family:sans-serif;margin:2em}td,th{padding:4px 10px;text-align:right}"
       << "th{background:#eee}img{max-width:100%;border:1px solid #ccc;margin:1em 0}</style>"
       << "</head><body>\n<h1>TubularShape demo: cylindrical parameterization</h1>\n"
       << "<p>Each tube is mapped onto a cylinder of radius 1 and optimal length h. Distortion "
       << "measures are area-weighted means; 1 means no distortion. A valid map has no flipped "
       << "triangles.</p>\n<table><tr><th>shape</th><th>method</th><th>vertices</th><th>h</th>"
       << "<th>Dirichlet</th><th>stretch</th><th>area</th><th>angle</th><th>flipped</th>"
       << "<th>seconds</th></tr>\n";
  for (const DemoRow& r : rows)
  {
    html << "<tr><td>" << r.shape << "</td><td>" << r.method << "</td><td>" << r.vertices
         << "</td><td>" << fixed(r.length, 3) << "</td><td>" << fixed(r.dirichlet, 4) << "</td><td>"
         << fixed(r.stretch, 4) << "</td><td>" << fixed(r.area, 4) << "</td><td>"
         << fixed(r.angle, 4) << "</td><td>" << r.flipped << "</td><td>" << fixed(r.seconds, 2)
         << "</td></tr>\n";
  }
  html << "</table>\n";
  for (const std::string& figure : figures)
  {
    html << "<h2>" << figure << "</h2>\n<img src=\"" << figure << "\" alt=\"" << figure << "\">\n";
  }
  html << "</body></html>\n";
}

} // namespace

int runDemo(const std::string& folder, std::ostream& out, std::ostream& err)
{
  // The demo's pictures need a display: say so before any work, and write nothing.
  const std::string reason = tubular::renderingUnavailableReason();
  if (!reason.empty())
  {
    err << "tubular demo: " << tubular::renderingHint(reason, tubular::currentCommandLine())
        << std::endl;
    return 1;
  }
  if (!makeFolder(folder))
  {
    err << "tubular demo: cannot create the folder '" << folder << "'" << std::endl;
    return 1;
  }
  try
  {
    out << "TubularShape demo: writing to " << folder << "/" << std::endl;
    std::vector<DemoCase> cases;
    cases.push_back({"vessel", "curved vessel",
                     tubular::toPolyData(tubular::phantoms::curvedVessel(4.0, 80.0, 64, 240))});
    tubular::phantoms::ColonSpec colonSpec;
    colonSpec.vertexCount = 60000;
    const tubular::phantoms::ColonPhantom colon = tubular::phantoms::colonPhantom(colonSpec);
    vtkSmartPointer<vtkPolyData> colonSurface = tubular::toPolyData(colon.mesh);
    vtkNew<vtkIntArray> polypLabels;
    polypLabels->SetName("PolypLabel");
    for (int label : colon.polypLabel)
    {
      polypLabels->InsertNextValue(label);
    }
    colonSurface->GetCellData()->AddArray(polypLabels);
    cases.push_back({"colon", "colon phantom", colonSurface});
    for (const DemoCase& demo : cases)
    {
      tubular::writeSurface(demo.surface, folder + "/" + demo.name + "-input.vtp");
    }

    vtkNew<vtkTubularScene> scene;
    std::vector<DemoRow> rows;
    std::vector<std::string> figures;
    out << "\n  shape     method    vertices         h Dirichlet   stretch      area     angle "
           "flipped  seconds\n";
    rows.push_back(runCase(scene, cases[0], "stretch", folder, out, figures));
    rows.push_back(runCase(scene, cases[0], "conformal", folder, out, figures));
    // The colon: the stretch map keeps areas; the conformal maps shrink the polyps.
    rows.push_back(runCase(scene, cases[1], "stretch", folder, out, figures));
    rows.push_back(runCase(scene, cases[1], "conformal", folder, out, figures));
    rows.push_back(runCase(scene, cases[1], "haker", folder, out, figures));
    out << "\nVirtual dissection of the colon:" << std::endl;
    dissect(scene, rows[2], rows[3], colon.polyps, folder, out, figures);
    out << "\nProne-supine registration of two scans of one colon (ColonRegistration):"
        << std::endl;
    registration(folder, out, figures);
    out << "\nSegmentation of a CT colonography phantom:" << std::endl;
    const DemoCase ct = {"ct-colon", "colon segmented from CT",
                         segmentCT(scene, folder, out, figures)};
    out << "\n  shape     method    vertices         h Dirichlet   stretch      area     angle "
           "flipped  seconds\n";
    rows.push_back(runCase(scene, ct, "stretch", folder, out, figures));
    out << "\nA statistical shape model of clavicle-like bones (TubularSSM):" << std::endl;
    const std::string modelFolder = shapeModel(folder, out, figures);
    out << "  the model: " << modelFolder << "/model.vtp (mean and modes), scores.csv, summary.json"
        << std::endl;
    out << "\nThe model analyzed (TubularSSMAnalysis):" << std::endl;
    analysis(folder, modelFolder, out, figures);
    out << "\nFixation plates that fit the clavicle-like population (PlateDesign):" << std::endl;
    plates(folder, modelFolder, out, figures);
    writeSummary(rows, figures, folder);
    out << "\nVolumes (.nrrd), models (.vtp, LPS), figures (.png), summary.txt and index.html are "
           "in "
        << folder << "/" << std::endl;
    return 0;
  }
  catch (const std::exception& error)
  {
    err << "tubular demo: " << error.what() << std::endl;
    return 1;
  }
}
