#include "SSMFit.h"

#include "Core/Errors.h"
#include "IO/AtomicFile.h"
#include "IO/MeshConversion.h"
#include "IO/MeshIO.h"
#include "IO/OutputFolder.h"
#include "IO/ReportText.h"
#include "IO/ShapeModelFolder.h"
#include "SSMPreparation.h"
#include "SSMSubjects.h"
#include "Scene/ArrayNames.h"
#include "Shape/Correspondence.h"
#include "Shape/Minimizer.h"
#include "Shape/ParameterLocator.h"
#include "Shape/ShapeModel.h"
#include "Spline/CylindricalSurface.h"
#include "Spline/Reparameterization.h"

#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>
#include <sstream>

namespace tubular::ssm
{

namespace
{

constexpr const char* kMarker = ".tubularssm-fit";

using Points = Eigen::Matrix<double, Eigen::Dynamic, 3>;

nlohmann::json modelSettings(const ShapeModelFolder& model)
{
  auto* a = vtkStringArray::SafeDownCast(model.model->GetFieldData()->GetAbstractArray("Settings"));
  if (!a || a->GetNumberOfValues() < 1)
  {
    return nlohmann::json::object();
  }
  const nlohmann::json j = nlohmann::json::parse(a->GetValue(0), nullptr, false);
  return j.is_object() ? j : nlohmann::json::object();
}

// The objective over the new subject's parameters alone (the last subject), the model's
// subjects held where `full` puts them.
struct LastSubject
{
  shape::CorrespondenceObjective& objective;
  Eigen::VectorXd full;
  int offset = 0, count = 0;
  double operator()(const Eigen::VectorXd& x, Eigen::VectorXd& gradient)
  {
    full.segment(offset, count) = x;
    Eigen::VectorXd g;
    const double value = objective(full, g);
    gradient = g.size() == full.size() ? Eigen::VectorXd(g.segment(offset, count))
                                       : Eigen::VectorXd::Zero(count);
    return value;
  }
};

// Minimizes over the last subject's blocks; returns mu at the result.
double optimizeLast(const std::vector<shape::CorrespondenceSubject>& subjects,
                    const shape::LandmarkGrid& landmarks,
                    const spline::ReparameterizationGrid* grid,
                    const shape::CorrespondenceSettings& settings, int blocks,
                    std::vector<shape::SubjectPose>& poses, double scale, int iterations,
                    double tolerance, const std::function<bool()>& keepGoing)
{
  shape::CorrespondenceObjective objective(subjects, landmarks, grid, nullptr, settings, blocks);
  objective.setTranslationScale(scale);
  const Eigen::VectorXd global;
  objective.setState(poses, global);
  LastSubject last{objective, objective.pack(poses, global), 0, 0};
  const int ns = static_cast<int>(subjects.size());
  last.count = objective.parameterCount() / ns;
  last.offset = last.count * (ns - 1);
  Eigen::VectorXd x = last.full.segment(last.offset, last.count);
  shape::MinimizerSettings m;
  m.maxIterations = iterations;
  m.gradientTolerance = tolerance;
  m.keepGoing = keepGoing;
  shape::minimize(std::ref(last), x, m);
  last.full.segment(last.offset, last.count) = x;
  Eigen::VectorXd unused;
  objective.unpack(last.full, poses, unused);
  return objective.descriptionLength(poses, global);
}

} // namespace

FitResult fitSubject(const std::string& modelFolder, const std::string& surfacePath,
                     const FitSettings& settings, const std::string& outputFolder)
{
  const auto say = [&](double f, const std::string& stage)
  {
    if (settings.progress)
    {
      settings.progress(f, stage);
    }
  };
  say(0.0, "reading the model");
  const ShapeModelFolder model = readShapeModelFolder(modelFolder);
  const FolderLock lock(outputFolder, "TubularSSM fit");
  checkOutputFolder(outputFolder, kMarker, "TubularSSM fit", {modelFolder, surfacePath});
  // The side: given, or both tried (a left bone fitted as a right one looks pathological).
  if (settings.side != 'L' && settings.side != 'R' && settings.side != '?')
  {
    throw InvalidInputError(std::string("side '") + settings.side + "' is neither L, R nor both");
  }
  const SubjectRecord record = subjectFromPath(surfacePath, settings.side == 'L' ? 'L' : 'R');
  const nlohmann::json stored = modelSettings(model);
  PreparationSettings prep;
  prep.method = stored.value("method", prep.method);
  prep.label = stored.value("label", prep.label);
  prep.inputKind = stored.value("inputKind", prep.inputKind);
  prep.threshold = stored.value("threshold", prep.threshold);
  prep.openingRadius = stored.value("openingRadius", prep.openingRadius);
  prep.repairResolution = stored.value("repairResolution", prep.repairResolution);
  shape::CorrespondenceSettings cs;
  cs.levels = stored.value("levels", cs.levels);
  cs.landmarks = stored.value("landmarks", cs.landmarks);
  cs.deformationWeight = stored.value("regularization", cs.deformationWeight);
  cs.cutoff = stored.value("cutoff", cs.cutoff);
  cs.maxIterations = stored.value("maxIterations", cs.maxIterations);
  cs.threads = settings.threads;
  const int controlPoints = stored.value("controlPoints", 16);
  const bool scaledModel = model.scales.size() == model.subjectCount();
  const int fitSamples = stored.value("fitSamples", 10000);
  const double h = model.length;
  const int ns = model.subjectCount();

  // The model's subjects as fixed surfaces: B-splines through their corresponded landmarks
  // (the landmark grid is their parameter domain now), in the model frame.
  say(0.15, "fitting the model's subjects");
  const int along = spline::alongKnotCount(controlPoints, h);
  std::vector<shape::CorrespondenceSubject> subjects(ns + 1);
  const Eigen::Matrix<double, Eigen::Dynamic, 2> samples =
      spline::uniformParameterSamples(fitSamples, h);
  CylindricalMap gridMap;
  gridMap.uv = model.parameters;
  gridMap.length = h;
  for (int i = 0; i < ns; ++i)
  {
    // Sampled densely over the landmark grid's triangles, as the subjects' meshes were.
    TriangleMesh grid = model.mean;
    grid.V = model.subjects[i];
    const shape::ParameterLocator onGrid(grid, gridMap);
    subjects[i].surface =
        spline::fitCylindricalSurface(samples, onGrid.sample(samples), controlPoints, along, h);
  }
  struct SideFit
  {
    FitResult result;
    Points modelFrame, own; // the landmarks in the model frame, and on the prepared subject
    Eigen::Matrix4d toModel = Eigen::Matrix4d::Identity(); // prepared subject -> model (RAS)
    bool mirrored = false;
    Eigen::VectorXd residual;
    int levels = 0;
    nlohmann::json preparation;
  };
  const auto fitSide = [&](char side, double progressStart, double progressSpan) -> SideFit
  {
    // The subject, prepared as the model's subjects were.
    SubjectRecord sideRecord = record;
    sideRecord.side = side;
    say(progressStart + 0.05 * progressSpan,
        "preparing " + record.id + " as a " + (side == 'L' ? "left" : "right") + " bone");
    PreparedSubject prepared = prepareSubject(sideRecord, prep, "", settings.threads);
    if (!prepared.ok)
    {
      throw InvalidInputError(prepared.problem);
    }
    prepared.map.uv.col(1) *= h / prepared.map.length;
    prepared.map.length = h;

    // The new subject, both ways round (its first end is not known): the better one is kept.
    Eigen::Vector3d meanCentroid;
    Eigen::Matrix3d meanCovariance;
    shape::areaMoments(model.mean, meanCentroid, meanCovariance);
    const Eigen::Matrix3d meanAxes = shape::principalRotation(meanCovariance);
    Eigen::Vector3d newCentroid;
    Eigen::Matrix3d newCovariance;
    shape::areaMoments(prepared.mesh, newCentroid, newCovariance);
    const Eigen::Matrix3d newAxes = shape::principalRotation(newCovariance);
    const double scale = std::sqrt(std::max(meanCovariance.trace(), 1e-12));
    const shape::LandmarkGrid rigidGrid = shape::landmarkGrid(cs.rigidLandmarks, h);
    // The model's tolerance for the true gradient of n_s + 1 subjects (errata E1, as the build).
    const double tolerance = cs.gradientTolerance / std::sqrt(static_cast<double>(ns));

    struct Candidate
    {
      bool swapped = false;
      std::vector<shape::SubjectPose> poses;
      double mu = std::numeric_limits<double>::infinity();
      CylindricalMap map;
      spline::CylindricalSurface surface;
    };
    Candidate best;
    double muBefore = 0.0;
    for (const bool swapped : {false, true})
    {
      say(progressStart + (swapped ? 0.3 : 0.2) * progressSpan,
          "rigid alignment" + std::string(swapped ? " (ends swapped)" : ""));
      CylindricalMap map = prepared.map;
      if (swapped)
      {
        for (Eigen::Index v = 0; v < map.uv.rows(); ++v)
        {
          map.uv(v, 0) = wrapAngle(-map.uv(v, 0));
          map.uv(v, 1) = h - map.uv(v, 1);
        }
      }
      const shape::ParameterLocator locator(prepared.mesh, map);
      subjects[ns].surface =
          spline::fitCylindricalSurface(samples, locator.sample(samples), controlPoints, along, h);
      shape::prepareSubjects(subjects);
      std::vector<shape::SubjectPose> poses(ns + 1);
      for (int i = 0; i < ns; ++i)
      {
        poses[i].translation = subjects[i].centre; // the model's subjects stay where they are
      }
      // Start: principal axes onto the mean's (four proper sign choices), times 72 angles.
      shape::CorrespondenceObjective rigid(subjects, rigidGrid, nullptr, nullptr, cs,
                                           shape::CorrespondenceObjective::Rotation |
                                               shape::CorrespondenceObjective::Translation |
                                               shape::CorrespondenceObjective::Angle);
      double startMu = std::numeric_limits<double>::infinity();
      shape::SubjectPose start;
      for (const Eigen::Vector3d signs : {Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(1, -1, -1),
                                          Eigen::Vector3d(-1, 1, -1), Eigen::Vector3d(-1, -1, 1)})
      {
        const Eigen::Matrix3d R = meanAxes.transpose() * signs.asDiagonal() * newAxes;
        const Eigen::Quaterniond q(R);
        for (int a = 0; a < 72; ++a)
        {
          poses[ns].quaternion = Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
          poses[ns].translation = meanCentroid;
          poses[ns].angle = 2.0 * M_PI * a / 72.0;
          const double mu = rigid.descriptionLength(poses, Eigen::VectorXd());
          if (mu < startMu)
          {
            startMu = mu;
            start = poses[ns];
          }
        }
      }
      poses[ns] = start;
      if (!swapped)
      {
        muBefore = startMu;
      }
      const double mu = optimizeLast(subjects, rigidGrid, nullptr, cs,
                                     shape::CorrespondenceObjective::Rotation |
                                         shape::CorrespondenceObjective::Translation |
                                         shape::CorrespondenceObjective::Angle,
                                     poses, scale, cs.maxIterations, tolerance, settings.keepGoing);
      if (mu < best.mu)
      {
        best = {swapped, poses, mu, map, subjects[ns].surface};
      }
    }
    muBefore = std::min(muBefore, best.mu);
    subjects[ns].surface = best.surface;
    shape::prepareSubjects(subjects);
    std::vector<shape::SubjectPose> poses = best.poses;

    // The model's levels, the new subject's reparameterization alone. The fold check looks at the
    // same points at every level (shape::foldCheckGrid), so a level starts where the last one was
    // accepted; one that cannot proceed keeps the level before it and says so.
    std::optional<spline::ReparameterizationGrid> previous;
    double mu = best.mu;
    int levelReached = 0;
    std::vector<std::string> warnings;
    for (int L = 1; L <= cs.levels; ++L)
    {
      say(progressStart + (0.4 + 0.5 * (L - 1) / std::max(1, cs.levels)) * progressSpan,
          "level " + std::to_string(L));
      const spline::ReparameterizationGrid grid = spline::ReparameterizationGrid::forLevel(L, h);
      std::vector<shape::SubjectPose> levelPoses = poses;
      for (auto& pose : levelPoses)
      {
        pose.deformation = previous ? previous->refine(pose.deformation)
                                    : Eigen::VectorXd::Zero(grid.parameterCount());
      }
      const shape::LandmarkGrid landmarks = shape::landmarkGrid(cs.landmarks << (2 * (L - 1)), h);
      try
      {
        mu = optimizeLast(
            subjects, landmarks, &grid, cs,
            shape::CorrespondenceObjective::Rotation | shape::CorrespondenceObjective::Translation |
                shape::CorrespondenceObjective::Angle | shape::CorrespondenceObjective::Deformation,
            levelPoses, scale, cs.maxIterations, tolerance * std::ldexp(1.0, -L),
            settings.keepGoing);
      }
      catch (const Error& error)
      {
        if (settings.keepGoing && !settings.keepGoing())
        {
          throw CancelledError("the fit was cancelled");
        }
        warnings.push_back("level " + std::to_string(L) + " could not proceed (" + error.what() +
                           "); the fit uses " +
                           (levelReached ? "level " + std::to_string(levelReached)
                                         : std::string("the rigid alignment")));
        break;
      }
      poses = levelPoses;
      previous = grid;
      levelReached = L;
    }

    // The subject's own mesh sampled at the model's landmarks through its maps (errata E22).
    say(progressStart + 0.9 * progressSpan, "describing the subject");
    // The model's landmark grid: around x along points, row j * around + i.
    shape::LandmarkGrid modelGrid;
    modelGrid.length = h;
    modelGrid.parameters = model.parameters;
    modelGrid.around = 1;
    while (modelGrid.around < model.landmarkCount() &&
           model.parameters(modelGrid.around, 1) == model.parameters(0, 1))
    {
      ++modelGrid.around;
    }
    modelGrid.along = model.landmarkCount() / modelGrid.around;
    if (modelGrid.count() != model.landmarkCount())
    {
      throw InvalidInputError("model folder '" + modelFolder +
                              "': its landmarks are not a regular grid of the cylinder");
    }
    shape::CorrespondenceState state;
    state.level = levelReached;
    state.poses = poses;
    const shape::ParameterLocator locator(prepared.mesh, best.map);
    const Points own = locator.sample(shape::subjectParameters(state, ns, modelGrid));
    const Eigen::Matrix4d toModel = shape::poseMatrix(poses[ns], subjects[ns].centre);
    Points x = (own * toModel.topLeftCorner<3, 3>().transpose()).rowwise() +
               toModel.topRightCorner<3, 1>().transpose();
    // A model of shape without size: the subject scaled about its centroid to the mean's
    // centroid size, as the model's subjects were.
    double sizeScale = 1.0;
    if (scaledModel)
    {
      const Eigen::RowVector3d c = x.colwise().mean(), cm = model.mean.V.colwise().mean();
      const double size = std::sqrt((x.rowwise() - c).squaredNorm() / x.rows());
      const double meanSize = std::sqrt((model.mean.V.rowwise() - cm).squaredNorm() / x.rows());
      sizeScale = meanSize / size;
      x = ((x.rowwise() - c) * sizeScale).rowwise() + c;
    }
    // Coefficients along the model's modes (Mode<j> = sqrt(lambda_j) times the unit mode). The
    // fit uses the modes that hold 99 % of the variance, as the Mahalanobis distance does: the
    // trailing modes' variances are the population's noise, and a subject projected on them
    // reaches several SD there whatever it is. Their coefficients are reported, not fitted.
    const int modes = static_cast<int>(model.variances.size());
    FitResult r;
    r.id = record.id;
    r.coefficients = Eigen::VectorXd::Zero(modes);
    const double total = model.variances.sum();
    double cumulative = 0.0;
    r.modesUsed = 0;
    while (r.modesUsed < modes && cumulative < 0.99 * total)
    {
      cumulative += model.variances(r.modesUsed++);
    }
    Points reconstruction = model.mean.V;
    const Points offset = x - model.mean.V;
    for (int j = 0; j < modes; ++j)
    {
      vtkDataArray* mode = model.model->GetPointData()->GetArray(
          (std::string(arrays::ModePrefix) + std::to_string(j + 1)).c_str());
      if (!mode || !(model.variances(j) > 0.0))
      {
        continue;
      }
      Points u(model.landmarkCount(), 3);
      for (int k = 0; k < model.landmarkCount(); ++k)
      {
        for (int c = 0; c < 3; ++c)
        {
          u(k, c) = mode->GetComponent(k, c) / std::sqrt(model.variances(j));
        }
      }
      const double b = (u.array() * offset.array()).sum();
      r.coefficients(j) = b / std::sqrt(model.variances(j));
      if (j < r.modesUsed)
      {
        reconstruction += b * u;
      }
    }
    r.mahalanobis = r.coefficients.head(r.modesUsed).norm();
    r.subjects = ns;
    const int kept = std::min<int>(r.modesUsed, static_cast<int>(model.coefficients.cols()));
    for (int i = 0; i < ns; ++i)
    {
      r.subjectsFarther += model.coefficients.row(i).head(kept).norm() > r.mahalanobis;
    }
    const Eigen::VectorXd residual = (x - reconstruction).rowwise().norm();
    r.residualMean = residual.mean();
    r.residualMax = residual.maxCoeff();
    r.descriptionLengthBefore = muBefore;
    r.descriptionLength = mu;
    r.endsSwapped = best.swapped;
    r.warnings = warnings;
    r.side = side;
    r.scale = sizeScale;
    SideFit out;
    out.result = r;
    out.modelFrame = x;
    out.own = own;
    out.toModel = toModel;
    out.mirrored = prepared.mirrored;
    out.residual = residual;
    out.levels = levelReached;
    out.preparation = prepared.report;
    return out;
  };
  std::vector<SideFit> fits;
  if (settings.side == '?')
  {
    fits.push_back(fitSide('R', 0.15, 0.42));
    fits.push_back(fitSide('L', 0.57, 0.42));
  }
  else
  {
    fits.push_back(fitSide(settings.side, 0.15, 0.84));
  }
  // Of the two sides, the one the model describes with the lower description length (the
  // correspondence's own measure, as for the end order of the model's subjects).
  std::size_t chosen = 0;
  for (std::size_t k = 1; k < fits.size(); ++k)
  {
    if (fits[k].result.descriptionLength < fits[chosen].result.descriptionLength)
    {
      chosen = k;
    }
  }
  SideFit& fit = fits[chosen];
  FitResult r = fit.result;
  r.sideGiven = settings.side != '?';
  if (fits.size() == 2)
  {
    const SideFit& other = fits[1 - chosen];
    r.otherSideMahalanobis = other.result.mahalanobis;
    r.otherSideResidualMean = other.result.residualMean;
    r.otherSideDescriptionLength = other.result.descriptionLength;
  }
  const int modes = static_cast<int>(model.variances.size());
  const Points& x = fit.modelFrame;
  const Eigen::VectorXd& residual = fit.residual;
  const int levelReached = fit.levels;

  // The files.
  nlohmann::json sidesJson = nlohmann::json::array();
  for (const SideFit& f : fits)
  {
    sidesJson.push_back({{"side", std::string(1, f.result.side)},
                         {"descriptionLength", f.result.descriptionLength},
                         {"mahalanobis", f.result.mahalanobis},
                         {"residualMeanMm", f.result.residualMean}});
  }
  StagedFolder staged(outputFolder, kMarker, "TubularSSM fit");
  // In the subject's own coordinates, as the model's corresponded/ files are, with the matrix
  // that takes it to the model frame (LPS, row-major; a mirror for a left bone) and the model
  // frame positions as a vector array.
  TriangleMesh fitted = model.mean;
  fitted.V = fit.own;
  if (fit.mirrored)
  {
    fitted.V.col(0) = -fitted.V.col(0);
    fitted.F.col(1).swap(fitted.F.col(2));
  }
  vtkSmartPointer<vtkPolyData> poly = toPolyData(fitted);
  poly->GetPointData()->AddArray(doubleArray("Residual", residual));
  poly->GetPointData()->AddArray(doubleArray(arrays::CylindricalCoordinates, model.parameters));
  {
    vtkNew<vtkDoubleArray> position;
    position->SetName("ModelFramePosition");
    position->SetNumberOfComponents(3);
    position->SetNumberOfTuples(x.rows());
    for (Eigen::Index k = 0; k < x.rows(); ++k)
    {
      position->SetTuple3(k, x(k, 0), x(k, 1), x(k, 2));
    }
    poly->GetPointData()->AddArray(position);
    const Eigen::Matrix4d rasToLps = Eigen::Vector4d(-1.0, -1.0, 1.0, 1.0).asDiagonal();
    const Eigen::Matrix4d mirror = Eigen::Vector4d(-1.0, 1.0, 1.0, 1.0).asDiagonal();
    const Eigen::Matrix4d toModelLps =
        rasToLps * fit.toModel * (fit.mirrored ? mirror : Eigen::Matrix4d::Identity()) * rasToLps;
    vtkNew<vtkDoubleArray> matrix;
    matrix->SetName(arrays::SubjectToModel);
    matrix->SetNumberOfComponents(16);
    matrix->SetNumberOfTuples(1);
    for (int row = 0; row < 4; ++row)
    {
      for (int col = 0; col < 4; ++col)
      {
        matrix->SetComponent(0, 4 * row + col, toModelLps(row, col));
      }
    }
    poly->GetFieldData()->AddArray(matrix);
  }
  writeSurface(poly, staged.file("fit.vtp"), CoordinateSystem::LPS);
  std::string csv = "mode,coefficient_sd,fitted\n";
  for (int j = 0; j < modes; ++j)
  {
    csv += std::to_string(j + 1) + "," + csvNumber(r.coefficients(j)) + "," +
           (j < r.modesUsed ? "1" : "0") + "\n";
  }
  writeFileAtomically(staged.file("coefficients.csv"), {csv});
  const nlohmann::json summary = {
      {"subject", r.id},
      {"source", surfacePath},
      {"model", modelFolder},
      {"coefficientsSD",
       std::vector<double>(r.coefficients.data(), r.coefficients.data() + r.coefficients.size())},
      {"mahalanobis", r.mahalanobis},
      {"mahalanobisModes", r.modesUsed},
      {"modelSubjectsFarther", r.subjectsFarther},
      {"modelSubjects", ns},
      {"residualMeanMm", r.residualMean},
      {"residualMaxMm", r.residualMax},
      {"descriptionLengthRigidStart", r.descriptionLengthBefore},
      {"descriptionLength", r.descriptionLength},
      {"endsSwapped", r.endsSwapped},
      {"side", std::string(1, r.side)},
      {"sideGiven", r.sideGiven},
      {"sides", sidesJson},
      {"fittedModes", r.modesUsed},
      {"procrustesScale", r.scale},
      {"coefficientsNotFittedSD",
       std::vector<double>(r.coefficients.data() + r.modesUsed,
                           r.coefficients.data() + r.coefficients.size())},
      {"levels", levelReached},
      {"warnings", r.warnings},
      {"preparation", fit.preparation}};
  writeFileAtomically(staged.file("fit.json"), {summary.dump(2) + "\n"});
  if (settings.keepGoing && !settings.keepGoing())
  {
    throw CancelledError("the fit was cancelled");
  }
  staged.commit();

  std::ostringstream text;
  text << "Subject " << r.id << " fitted to a model of " << ns << " subjects\n";
  text << "  coefficients (SD):";
  for (int j = 0; j < std::min(modes, 5); ++j)
  {
    text << " " << fixedNumber(r.coefficients(j), 2);
  }
  text << (modes > 5 ? " ..." : "") << "\n";
  text << "  Mahalanobis distance " << fixedNumber(r.mahalanobis, 2) << " over the first "
       << r.modesUsed << " modes (" << r.subjectsFarther << " of the model's " << ns
       << " subjects lie farther)\n";
  if (fits.size() == 2)
  {
    const char* name = r.side == 'L' ? "left" : "right";
    const char* otherName = r.side == 'L' ? "right" : "left";
    text << "  fitted as a " << name << " bone (no side given; both were tried): as a " << otherName
         << " one, Mahalanobis " << fixedNumber(r.otherSideMahalanobis, 2) << " and mean residual "
         << fixedNumber(r.otherSideResidualMean, 2) << " mm, description length "
         << fixedNumber(r.otherSideDescriptionLength, 2) << " against "
         << fixedNumber(r.descriptionLength, 2) << "\n";
  }
  else
  {
    text << "  fitted as a " << (r.side == 'L' ? "left" : "right") << " bone, as given\n";
  }
  if (r.modesUsed < modes)
  {
    text << "  the " << (modes - r.modesUsed) << " trailing modes (1 % of the variance) are not "
         << "fitted; their coefficients are in coefficients.csv\n";
  }
  text << "  residual to the model: mean " << fixedNumber(r.residualMean, 3) << " mm, largest "
       << fixedNumber(r.residualMax, 3) << " mm\n";
  for (const std::string& w : r.warnings)
  {
    text << "  warning: " << w << "\n";
  }
  r.report = text.str();
  say(1.0, "done");
  return r;
}

} // namespace tubular::ssm
