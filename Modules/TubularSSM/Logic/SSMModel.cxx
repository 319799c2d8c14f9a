#include "SSMModel.h"

#include "Core/Errors.h"
#include "Core/Parallel.h"
#include "IO/AtomicFile.h"
#include "IO/CoordinateSystem.h"
#include "IO/MeshConversion.h"
#include "IO/MeshIO.h"
#include "IO/OutputFolder.h"
#include "IO/ReportText.h"
#include "Mesh/TriangleTree.h"
#include "Scene/ArrayNames.h"
#include "Shape/ParameterLocator.h"
#include "Shape/RigidTransform.h"
#include "Shape/ShapeModel.h"
#include "Spline/CylindricalSurface.h"
#include "Statistics/Outliers.h"

#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <memory>
#include <optional>
#include <sstream>

namespace fs = std::filesystem;

namespace tubular::ssm
{

using shape::CorrespondenceState;
using shape::LandmarkGrid;

void claimOutputFolder(const std::string& folder, const std::vector<std::string>& inputs)
{
  checkOutputFolder(folder, kMarkerFile, "TubularSSM", inputs);
  std::error_code error;
  const fs::path path(folder);
  if (fs::exists(path / kMarkerFile, error))
  {
    return;
  }
  if (!fs::exists(path, error) && !fs::create_directory(path, error))
  {
    throw InvalidInputError("output folder '" + folder + "' cannot be created (" + error.message() +
                            ")");
  }
  FolderManifest incomplete;
  incomplete.module = "TubularSSM";
  incomplete.complete = false;
  incomplete.folders = {kCacheFolder};
  writeFolderManifest(folder, kMarkerFile, incomplete);
}

namespace
{

std::string fixed(double v, int digits)
{
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << v;
  return out.str();
}

double seconds(std::chrono::steady_clock::time_point start)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

Eigen::Vector3d endCentroid(const PreparedSubject& s, bool second)
{
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int count = 0;
  const double h = s.map.length;
  for (int v = 0; v < s.mesh.vertexCount(); ++v)
  {
    const double u1 = s.map.uv(v, 1);
    if (second ? u1 >= h * (1.0 - 1e-9) : u1 <= h * 1e-9)
    {
      sum += s.mesh.V.row(v).transpose();
      ++count;
    }
  }
  return count ? Eigen::Vector3d(sum / count) : Eigen::Vector3d(Eigen::Vector3d::Zero());
}

// Swaps the ends of a map: (u0, u1) -> (-u0, h - u1) keeps its orientation.
void swapEnds(CylindricalMap& map)
{
  for (Eigen::Index v = 0; v < map.uv.rows(); ++v)
  {
    map.uv(v, 0) = wrapAngle(-map.uv(v, 0));
    map.uv(v, 1) = map.length - map.uv(v, 1);
  }
}

const SubjectRecord* recordOf(const std::vector<SubjectRecord>& records, const std::string& id)
{
  const auto it = std::find_if(records.begin(), records.end(),
                               [&](const SubjectRecord& r) { return r.id == id; });
  return it == records.end() ? nullptr : &*it;
}

nlohmann::json vectorJson(const Eigen::Vector3d& v)
{
  return nlohmann::json::array({v.x(), v.y(), v.z()});
}

// The centroid of a prepared subject's first end (axial 0) in its input coordinates, LPS.
Eigen::Vector3d firstEndInInput(const PreparedSubject& s)
{
  Eigen::Vector3d p = endCentroid(s, false);
  if (s.mirrored)
  {
    p.x() = -p.x();
  }
  return Eigen::Vector3d(-p.x(), -p.y(), p.z());
}

vtkSmartPointer<vtkDoubleArray> vectorArray(const char* name,
                                            const Eigen::Matrix<double, Eigen::Dynamic, 3>& values)
{
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->SetNumberOfComponents(3);
  a->SetNumberOfTuples(values.rows());
  for (Eigen::Index k = 0; k < values.rows(); ++k)
  {
    a->SetTuple3(k, values(k, 0), values(k, 1), values(k, 2));
  }
  return a;
}

void addField(vtkPolyData* poly, const char* name, const Eigen::MatrixXd& values)
{
  poly->GetFieldData()->AddArray(doubleArray(name, values));
}

void addStrings(vtkPolyData* poly, const char* name, const std::vector<std::string>& values)
{
  poly->GetFieldData()->AddArray(stringArray(name, values));
}

// A triangulated landmark grid with the points given and its cylindrical coordinates; `mirrored`
// (points mirrored back into a left subject's coordinates) turns the triangles round with them so
// that they face outward.
vtkSmartPointer<vtkPolyData> gridSurface(const LandmarkGrid& grid,
                                         const Eigen::Matrix<double, Eigen::Dynamic, 3>& points,
                                         bool mirrored = false)
{
  TriangleMesh mesh;
  mesh.V = points;
  mesh.F = grid.faces();
  if (mirrored)
  {
    mesh.F.col(1).swap(mesh.F.col(2));
  }
  vtkSmartPointer<vtkPolyData> poly = toPolyData(mesh);
  vtkNew<vtkDoubleArray> uv;
  uv->SetName(arrays::CylindricalCoordinates);
  uv->SetNumberOfComponents(2);
  uv->SetNumberOfTuples(grid.count());
  for (int k = 0; k < grid.count(); ++k)
  {
    uv->SetTuple2(k, grid.parameters(k, 0), grid.parameters(k, 1));
  }
  poly->GetPointData()->AddArray(uv);
  vtkNew<vtkDoubleArray> length;
  length->SetName(arrays::CylinderLength);
  length->InsertNextValue(grid.length);
  poly->GetFieldData()->AddArray(length);
  return poly;
}

// RAS x -> LPS, and the mirror of a left subject.
const Eigen::Matrix4d kRasToLps = Eigen::Vector4d(-1.0, -1.0, 1.0, 1.0).asDiagonal();
const Eigen::Matrix4d kMirror = Eigen::Vector4d(-1.0, 1.0, 1.0, 1.0).asDiagonal();

std::string csvCell(const std::string& text)
{
  if (text.find_first_of(",\"\n") == std::string::npos)
  {
    return text;
  }
  std::string out = "\"";
  for (char c : text)
  {
    out += c == '"' ? std::string("\"\"") : std::string(1, c);
  }
  return out + "\"";
}

std::string exact(double v)
{
  std::ostringstream out;
  out << std::setprecision(17) << v;
  return out.str();
}

} // namespace

ModelResult buildModel(const std::vector<SubjectRecord>& records,
                       std::vector<PreparedSubject>& prepared,
                       const std::vector<std::pair<std::string, std::string>>& skipped,
                       const ModelSettings& settings, const std::string& outputFolder,
                       const nlohmann::json& runInformation)
{
  const int ns = static_cast<int>(prepared.size());
  if (ns < 3)
  {
    throw InvalidInputError("a shape model needs at least 3 usable subjects; " +
                            std::to_string(ns) + (ns == 1 ? " was" : " were") + " prepared");
  }
  const auto& progress = settings.correspondence.progress;
  const auto say = [&](double f, const std::string& text)
  {
    if (progress)
    {
      progress(f, text);
    }
  };
  const int threads = settings.correspondence.threads;
  nlohmann::json timing;
  auto start = std::chrono::steady_clock::now();

  // Every domain rescaled to the mean length (§5.6.1); the end orders are decided with the
  // correspondence (a table's end point fixes a subject's).
  double meanLength = 0.0;
  for (const auto& s : prepared)
  {
    meanLength += s.map.length / ns;
  }
  for (auto& s : prepared)
  {
    s.report["ownLength"] = s.map.length;
    s.map.uv.col(1) *= meanLength / s.map.length;
    s.map.length = meanLength;
  }
  timing["mean length"] = seconds(start);

  // B-spline fits (§3.3.2, errata E7, E20).
  start = std::chrono::steady_clock::now();
  say(0.02, "fitting B-spline surfaces");
  std::vector<std::unique_ptr<shape::ParameterLocator>> locators(ns);
  std::vector<shape::CorrespondenceSubject> subjects(ns);
  std::vector<double> fitRms(ns, 0.0);
  const int along = spline::alongKnotCount(settings.controlPoints, meanLength);
  parallelFor(
      ns, threads,
      [&](int i)
      {
        locators[i] = std::make_unique<shape::ParameterLocator>(prepared[i].mesh, prepared[i].map);
        const auto samples = spline::uniformParameterSamples(settings.fitSamples, meanLength);
        const auto points = locators[i]->sample(samples);
        subjects[i].surface = spline::fitCylindricalSurface(samples, points, settings.controlPoints,
                                                            along, meanLength);
        double sum = 0.0;
        for (Eigen::Index k = 0; k < samples.rows(); ++k)
        {
          sum +=
              (subjects[i].surface.point(samples(k, 0), samples(k, 1)) - points.row(k).transpose())
                  .squaredNorm();
        }
        fitRms[i] = std::sqrt(sum / samples.rows());
        const SubjectRecord* record = recordOf(records, prepared[i].id);
        subjects[i].orientationFixed = record && record->firstEnd.has_value();
      });
  shape::prepareSubjects(subjects);
  timing["B-spline fits"] = seconds(start);

  // The correspondence.
  start = std::chrono::steady_clock::now();
  shape::CorrespondenceSettings correspondence = settings.correspondence;
  correspondence.progress = [&](double f, const std::string& text) { say(0.05 + 0.85 * f, text); };
  const shape::CorrespondenceResult result =
      shape::optimizeCorrespondence(subjects, correspondence);
  if (result.cancelled)
  {
    throw SolverError("the run was cancelled");
  }
  timing["correspondence"] = seconds(start);
  std::vector<std::string> warnings = runInformation.value("warnings", std::vector<std::string>());
  warnings.insert(warnings.end(), result.warnings.begin(), result.warnings.end());
  std::vector<nlohmann::json> endOrders(ns);
  for (int i = 0; i < ns; ++i)
  {
    const shape::OrientationReport& o = result.orientations.at(i);
    PreparedSubject ends = prepared[i];
    if (o.reversed)
    {
      swapEnds(ends.map);
    }
    nlohmann::json e = {
        {"firstEndLPS", vectorJson(firstEndInInput(ends))},
        {"turned", o.reversed},
        {"givenByTable", o.fixed},
        {"margin", std::isfinite(o.margin) ? nlohmann::json(o.margin) : nlohmann::json(nullptr)},
        {"clear", o.clear}};
    const std::string& id = prepared[i].id;
    if (o.fixed && o.margin < 0.0)
    {
      warnings.push_back("subject " + id +
                         ": its end order is given by the table's first_end, "
                         "but the other order would lower the description length by " +
                         fixed(-o.margin, 3) + "; check its first_end");
    }
    else if (!o.fixed && !o.clear)
    {
      warnings.push_back(
          "subject " + id + ": which end comes first cannot be told (the two orders differ by " +
          (std::isfinite(o.margin) ? fixed(o.margin, 3) : std::string("an unknown amount")) +
          " in description length, less than " +
          fixed(settings.correspondence.orientationMargin, 2) +
          "); give its first end in the subject table's first_end column");
    }
    endOrders[i] = e;
  }

  // Every subject's own mesh sampled through its maps (errata E22), after every stage.
  start = std::chrono::steady_clock::now();
  say(0.9, "sampling the subjects through their maps");
  const int levels = settings.correspondence.levels;
  const int finalLandmarks = levels > 0 ? settings.correspondence.landmarks << (2 * (levels - 1))
                                        : settings.correspondence.rigidLandmarks;
  const LandmarkGrid grid = shape::landmarkGrid(finalLandmarks, meanLength);
  const int np = grid.count();
  const int states = static_cast<int>(result.states.size());
  // points[state][subject]: modelling coordinates.
  std::vector<std::vector<Eigen::Matrix<double, Eigen::Dynamic, 3>>> points(
      states, std::vector<Eigen::Matrix<double, Eigen::Dynamic, 3>>(ns));
  parallelFor(ns * states, threads,
              [&](int job)
              {
                const int state = job / ns, i = job % ns;
                points[state][i] =
                    locators[i]->sample(shape::subjectParameters(result.states[state], i, grid));
              });
  const CorrespondenceState& final = result.final();
  std::vector<Eigen::Matrix4d> toModel(ns); // modelling coordinates -> model frame, RAS
  shape::LandmarkMatrix Y(3 * np, ns);
  for (int i = 0; i < ns; ++i)
  {
    toModel[i] = shape::poseMatrix(final.poses[i], subjects[i].centre);
    for (int k = 0; k < np; ++k)
    {
      Y.block<3, 1>(3 * k, i) =
          toModel[i].topLeftCorner<3, 3>() * points.back()[i].row(k).transpose() +
          toModel[i].topRightCorner<3, 1>();
    }
  }
  // Procrustes scaling (shape without size): about each subject's centroid, to the mean
  // centroid size, so the model stays in mm. The correspondence above saw true sizes.
  Eigen::VectorXd centroidSizes = Eigen::VectorXd::Zero(ns), scales = Eigen::VectorXd::Ones(ns);
  for (int i = 0; i < ns; ++i)
  {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int k = 0; k < np; ++k)
    {
      c += Y.block<3, 1>(3 * k, i) / np;
    }
    double sum = 0.0;
    for (int k = 0; k < np; ++k)
    {
      sum += (Y.block<3, 1>(3 * k, i) - c).squaredNorm();
    }
    centroidSizes(i) = std::sqrt(sum / np);
  }
  if (settings.scaling)
  {
    const double meanSize = centroidSizes.mean();
    for (int i = 0; i < ns; ++i)
    {
      scales(i) = meanSize / centroidSizes(i);
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (int k = 0; k < np; ++k)
      {
        c += Y.block<3, 1>(3 * k, i) / np;
      }
      for (int k = 0; k < np; ++k)
      {
        Y.block<3, 1>(3 * k, i) = c + scales(i) * (Y.block<3, 1>(3 * k, i) - c);
      }
    }
  }
  const shape::PointDistributionModel pdm = shape::buildPointDistributionModel(Y);
  const double mu = shape::descriptionLength(Y, settings.correspondence.cutoff).value;
  // Subjects far outside the others (a wrong side, a wrong bone, a bad segmentation).
  std::optional<stats::OutlierReport> outliers;
  if (ns >= 4)
  {
    outliers = stats::leaveOneOutOutliers(Y);
  }
  for (int i = 0; i < ns; ++i)
  {
    const nlohmann::json& report = prepared[i].report;
    if (report.contains("warnings"))
    {
      for (const auto& w : report["warnings"])
      {
        warnings.push_back("subject " + prepared[i].id + ": " + w.get<std::string>());
      }
    }
    // The correspondence sees each subject through its B-spline surface (errata E20): one that
    // lies farther from its mesh than half a millimetre (half a voxel of a 1 mm CT) smooths away
    // what the model is about.
    if (fitRms[i] > 0.5)
    {
      warnings.push_back("subject " + prepared[i].id + ": its B-spline surface (" +
                         std::to_string(settings.controlPoints) + " control points around) lies " +
                         fixed(fitRms[i], 2) +
                         " mm (RMS) from its mesh, so details of that size are lost to the "
                         "correspondence (a finer grid, the ControlPoints setting, follows it "
                         "closer)");
    }
    if (outliers && outliers->outlier(i))
    {
      warnings.push_back(
          "subject " + prepared[i].id + " lies far outside the others: its Mahalanobis distance " +
          "from the model of the other subjects is " + fixed(outliers->distance(i), 1) +
          " SD over " + std::to_string(outliers->modes(i)) + " modes, where 99.9 % of subjects " +
          "of such a population lie within " + fixed(outliers->threshold(i), 1) +
          " (check its segmentation, its side and that it is the same bone)");
    }
  }
  // Stages that stopped at their iteration limit did not converge: their description length may
  // still fall with more iterations.
  std::vector<std::string> capped;
  for (const auto& stage : result.stages)
  {
    if (stage.stop == "iteration limit")
    {
      capped.push_back(stage.name);
    }
  }
  if (!capped.empty())
  {
    std::string names;
    for (std::size_t c = 0; c < capped.size(); ++c)
    {
      names += (c == 0 ? "" : c + 1 == capped.size() ? " and " : ", ") + capped[c];
    }
    warnings.push_back("the optimization did not converge: " + names +
                       (capped.size() == 1 ? " stopped" : " stopped") +
                       " at the iteration limit (" +
                       std::to_string(settings.correspondence.maxIterations) +
                       " iterations) with the description length still falling; a larger "
                       "maxIterations may lower it further");
  }
  // The mean's length in millimetres: along the centres of its rings of landmarks.
  double meanLengthMm = 0.0;
  {
    Eigen::Vector3d previousCentre = Eigen::Vector3d::Zero();
    for (int j = 0; j < grid.along; ++j)
    {
      Eigen::Vector3d centre = Eigen::Vector3d::Zero();
      for (int a = 0; a < grid.around; ++a)
      {
        centre += pdm.mean.segment<3>(3 * (j * grid.around + a));
      }
      centre /= std::max(1, grid.around);
      if (j > 0)
      {
        meanLengthMm += (centre - previousCentre).norm();
      }
      previousCentre = centre;
    }
  }
  timing["sampling and model"] = seconds(start);

  // The files.
  start = std::chrono::steady_clock::now();
  say(0.95, "writing the model");
  // Assembled beside the output folder and put in its place whole, so that the folder is always
  // one run's: a rebuild leaves no file of a subject that is gone, and a run killed while writing
  // leaves the previous model as it was.
  StagedFolder staged(outputFolder, kMarkerFile, "TubularSSM");
  const fs::path out(staged.path());
  std::error_code error;
  for (const char* sub : {"subjects", "corresponded", "stages"})
  {
    fs::create_directories(out / sub, error);
  }
  std::vector<std::string> ids, groups, sides, pairs;
  for (const auto& s : prepared)
  {
    const auto record = std::find_if(records.begin(), records.end(),
                                     [&](const SubjectRecord& r) { return r.id == s.id; });
    ids.push_back(s.id);
    groups.push_back(record != records.end() ? record->group : "");
    sides.push_back(std::string(1, record != records.end() ? record->side : 'R'));
    pairs.push_back(record != records.end() ? record->pair : "");
  }
  const int modes = static_cast<int>(pdm.variances.size());
  Eigen::Matrix<double, Eigen::Dynamic, 3> mean(np, 3);
  for (int k = 0; k < np; ++k)
  {
    mean.row(k) = pdm.mean.segment<3>(3 * k).transpose();
  }
  vtkSmartPointer<vtkPolyData> model = gridSurface(grid, mean);
  for (int m = 0; m < modes; ++m)
  {
    Eigen::Matrix<double, Eigen::Dynamic, 3> mode(np, 3);
    const double sd = std::sqrt(pdm.variances(m));
    for (int k = 0; k < np; ++k)
    {
      mode.row(k) = sd * pdm.modes.block<3, 1>(3 * k, m).transpose();
    }
    model->GetPointData()->AddArray(
        vectorArray((std::string(arrays::ModePrefix) + std::to_string(m + 1)).c_str(), mode));
  }
  Eigen::MatrixXd coefficients(ns, std::max(1, modes));
  coefficients.setZero();
  for (int m = 0; m < modes; ++m)
  {
    coefficients.col(m) = pdm.coefficients.col(m) / std::sqrt(pdm.variances(m));
  }
  addField(model, arrays::Variances, pdm.variances);
  addField(model, arrays::VariancesPerLandmark, pdm.variances / np);
  addField(model, arrays::SubjectCoefficients, coefficients);
  addField(model, "DescriptionLength", Eigen::VectorXd::Constant(1, mu));
  if (settings.scaling)
  {
    addField(model, arrays::SubjectCentroidSizes, centroidSizes);
    addField(model, arrays::SubjectScales, scales);
  }
  addStrings(model, arrays::SubjectIds, ids);
  addStrings(model, arrays::Groups, groups);
  addStrings(model, arrays::Sides, sides);
  addStrings(model, arrays::Pairs, pairs);
  addStrings(model, "Settings",
             {runInformation.value("settings", nlohmann::json::object()).dump()});
  // The mode arrays turn to LPS with the points (as every vector array does).
  writeSurface(model, (out / "model.vtp").string(), CoordinateSystem::LPS);

  const auto writeCorresponded = [&](const fs::path& folder, int state, int i, bool withMatrix)
  {
    Eigen::Matrix<double, Eigen::Dynamic, 3> p = points[state][i];
    if (prepared[i].mirrored)
    {
      p.col(0) = -p.col(0);
    }
    vtkSmartPointer<vtkPolyData> poly = gridSurface(grid, p, prepared[i].mirrored);
    const Eigen::Matrix4d toModelRas =
        shape::poseMatrix(result.states[state].poses[i], subjects[i].centre) *
        (prepared[i].mirrored ? kMirror : Eigen::Matrix4d::Identity());
    const Eigen::Matrix4d toModelLps = kRasToLps * toModelRas * kRasToLps;
    if (withMatrix)
    {
      Eigen::Matrix<double, 1, 16> rowMajor;
      for (int r = 0; r < 4; ++r)
      {
        for (int c = 0; c < 4; ++c)
        {
          rowMajor(4 * r + c) = toModelLps(r, c);
        }
      }
      addField(poly, arrays::SubjectToModel, rowMajor);
    }
    writeSurface(poly, (folder / (ids[i] + ".vtp")).string(), CoordinateSystem::LPS);
  };
  parallelFor(ns, threads,
              [&](int i)
              {
                writeCorresponded(out / "corresponded", states - 1, i, true);
                for (int state = 0; state < states; ++state)
                {
                  const fs::path folder = out / "stages" / result.states[state].stage;
                  fs::create_directories(folder, error);
                  writeCorresponded(folder, state, i, true);
                }
                // The prepared input surface with its own map, its ends in the model's order.
                CylindricalMap map = prepared[i].map;
                if (final.isReversed(i))
                {
                  swapEnds(map);
                }
                TriangleMesh mesh = inputCoordinates(prepared[i]);
                vtkSmartPointer<vtkPolyData> poly = toPolyData(mesh);
                vtkNew<vtkDoubleArray> uv;
                uv->SetName(arrays::CylindricalCoordinates);
                uv->SetNumberOfComponents(2);
                uv->SetNumberOfTuples(mesh.vertexCount());
                for (int v = 0; v < mesh.vertexCount(); ++v)
                {
                  uv->SetTuple2(v, map.uv(v, 0), map.uv(v, 1));
                }
                poly->GetPointData()->AddArray(uv);
                vtkNew<vtkDoubleArray> length;
                length->SetName(arrays::CylinderLength);
                length->InsertNextValue(meanLength);
                poly->GetFieldData()->AddArray(length);
                writeSurface(poly, (out / "subjects" / (ids[i] + ".vtp")).string(),
                             CoordinateSystem::LPS);
              });

  std::ostringstream scores;
  scores << "id,group,side";
  for (int m = 0; m < modes; ++m)
  {
    scores << ",b" << (m + 1);
  }
  scores << ",centroid_size_mm\n";
  for (int i = 0; i < ns; ++i)
  {
    scores << csvCell(ids[i]) << "," << csvCell(groups[i]) << "," << sides[i];
    for (int m = 0; m < modes; ++m)
    {
      scores << "," << exact(coefficients(i, m));
    }
    scores << "," << exact(centroidSizes(i)) << "\n";
  }
  writeFileAtomically((out / "scores.csv").string(), {scores.str()});
  timing["writing"] = seconds(start);

  // summary.json.
  nlohmann::json summary = runInformation;
  summary["module"] = "TubularSSM";
  summary["subjectsModelled"] = ns;
  summary["meanLength"] = meanLength;
  summary["meanLengthUnit"] = "cylinder radii (the map's cylinder has radius 1)";
  summary["meanLengthMm"] = meanLengthMm;
  summary["landmarks"] = np;
  summary["scaling"] = {
      {"procrustes", settings.scaling},
      {"meanCentroidSizeMm", centroidSizes.mean()},
      {"note", settings.scaling ? "each subject's landmarks were scaled about their centroid to "
                                  "the mean centroid size before the modes were computed: the "
                                  "modes are shape without size; corresponded/ keeps true size"
                                : "no scaling: size is part of the modes"}};
  summary["modes"] = modes;
  summary["descriptionLength"] = mu;
  if (!result.stages.empty())
  {
    summary["descriptionLengthLastStage"] = result.stages.back().descriptionLength;
  }
  summary["descriptionLengthNote"] =
      "descriptionLength is of the landmarks sampled on each subject's own mesh through its map "
      "(the model written here); the stages' values are of the same landmarks on the subjects' "
      "B-spline surfaces, which the optimization sees, so the two differ by the B-spline fit";
  summary["variances"] = std::vector<double>(pdm.variances.data(), pdm.variances.data() + modes);
  summary["reference"] = ids[std::max(0, result.reference)];
  if (!result.note.empty())
  {
    summary["note"] = result.note;
  }
  summary["warnings"] = warnings;
  summary["converged"] = capped.empty();
  summary["stagesAtIterationLimit"] = capped;
  nlohmann::json stages = nlohmann::json::array();
  for (const auto& stage : result.stages)
  {
    stages.push_back({{"name", stage.name},
                      {"descriptionLengthBefore", stage.descriptionLengthBefore},
                      {"descriptionLength", stage.descriptionLength},
                      {"landmarks", stage.landmarks},
                      {"iterations", stage.iterations},
                      {"evaluations", stage.evaluations},
                      {"gradientNorm", stage.gradientNorm},
                      {"seconds", stage.seconds},
                      {"secondsPerEvaluation", stage.secondsPerEvaluation},
                      {"minimumDeterminant", stage.minimumDeterminant},
                      {"meanStretchBefore", stage.meanStretchBefore},
                      {"meanStretch", stage.meanStretch},
                      {"stop", stage.stop},
                      {"failed", stage.failed},
                      {"barrier", stage.barrier},
                      {"kept", std::any_of(result.states.begin(), result.states.end(),
                                           [&](const CorrespondenceState& s)
                                           { return s.stage == stage.name; })}});
  }
  summary["stages"] = stages;
  nlohmann::json subjectReports = nlohmann::json::object();
  for (int i = 0; i < ns; ++i)
  {
    nlohmann::json r = prepared[i].report;
    r["fitRms"] = fitRms[i];
    r["endOrder"] = endOrders[i];
    if (outliers)
    {
      r["outlier"] = {{"mahalanobisLeaveOneOut", outliers->distance(i)},
                      {"modes", outliers->modes(i)},
                      {"limit", outliers->threshold(i)},
                      {"outlier", static_cast<bool>(outliers->outlier(i))}};
    }
    r["fromCache"] = prepared[i].fromCache;
    r["centroidSizeMm"] = centroidSizes(i);
    if (settings.scaling)
    {
      r["scale"] = scales(i);
    }
    subjectReports[ids[i]] = r;
  }
  summary["subjects"] = subjectReports;
  nlohmann::json skippedList = nlohmann::json::array();
  for (const auto& [id, why] : skipped)
  {
    skippedList.push_back({{"id", id}, {"problem", why}});
  }
  summary["skipped"] = skippedList;
  summary["times"] = timing;
  writeFileAtomically((out / "summary.json").string(), {summary.dump(2) + "\n"});
  if (correspondence.keepGoing && !correspondence.keepGoing())
  {
    throw SolverError("the run was cancelled");
  }
  staged.adopt((fs::path(outputFolder) / kCacheFolder).string(), kCacheFolder);
  staged.commit();

  ModelResult r;
  r.model = model;
  r.modelled = ns;
  r.descriptionLength = mu;
  r.meanLength = meanLength;
  r.meanLengthMm = meanLengthMm;
  r.note = result.note;
  r.warnings = warnings;
  std::ostringstream text;
  text << "Model of " << ns << " subjects, " << np << " landmarks, " << modes
       << " modes, mean length h = " << fixed(meanLength, 3) << "\n";
  for (const auto& stage : result.stages)
  {
    text << "  " << std::left << std::setw(8) << stage.name << std::right << " description length "
         << fixed(stage.descriptionLengthBefore, 2) << " -> " << fixed(stage.descriptionLength, 2)
         << ", " << stage.iterations << " iterations, " << fixed(stage.seconds, 1)
         << " s, min det J " << fixed(stage.minimumDeterminant, 3)
         << (stage.stop == "converged" ? std::string() : ", stopped by " + stage.stop) << "\n";
  }
  for (const std::string& w : warnings)
  {
    text << "  warning: " << w << "\n";
  }
  double worstFit = 0.0;
  for (double f : fitRms)
  {
    worstFit = std::max(worstFit, f);
  }
  text << "  description length of the model (mesh-sampled): " << fixed(mu, 2)
       << "; largest B-spline fit RMS " << fixed(worstFit, 3) << " mm\n";
  if (modes > 0)
  {
    text << "  first modes:";
    for (int m = 0; m < std::min(modes, 5); ++m)
    {
      text << " " << fixed(100.0 * pdm.variances(m) / pdm.totalVariance, 1) << " %";
    }
    text << " of the variance\n";
  }
  // One line that says how the run went, the last of the report.
  std::vector<std::string> reasons;
  int repaired = 0;
  double repairDistance = 0.0;
  for (const auto& s : prepared)
  {
    if (s.report.contains("repair") && s.report["repair"].is_object())
    {
      ++repaired;
      repairDistance += s.report["repair"].value("meanDistance", 0.0);
      const std::string why = s.report.value("repairReason", std::string("a defect"));
      if (std::find(reasons.begin(), reasons.end(), why) == reasons.end())
      {
        reasons.push_back(why);
      }
    }
  }
  std::ostringstream line;
  line << "Summary: " << ns << " of " << (ns + static_cast<int>(skipped.size()))
       << " subjects modelled, " << repaired << " repaired";
  if (repaired > 0)
  {
    line << " (";
    for (std::size_t k = 0; k < reasons.size(); ++k)
    {
      line << (k ? ", " : "") << reasons[k];
    }
    line << "; mean distance " << fixed(repairDistance / repaired, 2) << " mm)";
  }
  line << ", " << skipped.size() << " skipped; mean length " << fixed(meanLengthMm, 1) << " mm; ";
  // What the openings of closed surfaces took (per subject in summary.json, openingLoss).
  int opened = 0;
  double deepest = 0.0, widest = 0.0;
  for (const auto& s : prepared)
  {
    if (s.report.contains("openingLoss") && s.report["openingLoss"].is_array())
    {
      ++opened;
      widest = std::max(widest, s.report.value("openingRadius", 0.0));
      for (const auto& end : s.report["openingLoss"])
      {
        deepest = std::max(deepest, end.value("depthMm", 0.0));
      }
    }
  }
  if (opened > 0)
  {
    line << opened << " opened at both ends (radius up to " << fixed(widest, 1) << " mm, at most "
         << fixed(deepest, 1) << " mm deep); ";
  }
  if (capped.empty())
  {
    line << "no stage stopped at its iteration limit";
  }
  else
  {
    line << capped.size() << " of " << result.stages.size()
         << " stages stopped at the iteration limit (" << settings.correspondence.maxIterations
         << "): not converged";
  }
  r.summaryLine = line.str();
  r.repaired = repaired;
  r.converged = capped.empty();
  text << r.summaryLine << "\n";
  r.report = text.str();
  return r;
}

} // namespace tubular::ssm
