#include "SSMAnalysis.h"

#include "SSMSubjects.h"

#include "Core/Errors.h"
#include "IO/AtomicFile.h"
#include "IO/MeshConversion.h"
#include "IO/MeshIO.h"
#include "IO/OutputFolder.h"
#include "IO/ReportText.h"
#include "IO/ShapeModelFolder.h"
#include "Rendering/ChartRenderer.h"
#include "Rendering/DisplayCheck.h"
#include "Rendering/DissectionRenderer.h"
#include "Rendering/IsolatedDrawing.h"
#include "Rendering/ParameterizationDisplay.h"
#include "Rendering/SurfaceRenderer.h"
#include "Scene/ArrayNames.h"
#include "Scene/FlatModel.h"
#include "Unfolding/Centreline.h"
#include "Unfolding/FlatMesh.h"
#include "Unfolding/ShadingNormals.h"

#include <vtkAppendPolyData.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkMath.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSphereSource.h>
#include <vtkTensorGlyph.h>
#include <vtkUnsignedCharArray.h>

#include <Eigen/Eigenvalues>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>

namespace fs = std::filesystem;

namespace tubular::ssm
{

namespace
{

constexpr const char* kMarker = ".tubularssm-analysis";

std::string fileSafe(const std::string& name)
{
  std::string out;
  for (char c : name)
  {
    out += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' ? c : '_';
  }
  return out.empty() ? "group" : out;
}

// The mean on its grid, with the model's cylindrical coordinates.
vtkSmartPointer<vtkPolyData> meanSurface(const ShapeModelFolder& model,
                                         const Eigen::Matrix<double, Eigen::Dynamic, 3>& points)
{
  TriangleMesh mesh = model.mean;
  mesh.V = points;
  vtkSmartPointer<vtkPolyData> poly = toPolyData(mesh);
  vtkNew<vtkDoubleArray> uv;
  uv->SetName(arrays::CylindricalCoordinates);
  uv->SetNumberOfComponents(2);
  uv->SetNumberOfTuples(model.landmarkCount());
  for (int k = 0; k < model.landmarkCount(); ++k)
  {
    uv->SetTuple2(k, model.parameters(k, 0), model.parameters(k, 1));
  }
  poly->GetPointData()->AddArray(uv);
  vtkNew<vtkDoubleArray> h;
  h->SetName(arrays::CylinderLength);
  h->InsertNextValue(model.length);
  poly->GetFieldData()->AddArray(h);
  return poly;
}

void addPointArray(vtkPolyData* poly, const char* name, const Eigen::MatrixXd& values)
{
  poly->GetPointData()->AddArray(doubleArray(name, values));
}

// A point array's per-triangle mean as a cell array, for the renderers.
void addCellMean(vtkPolyData* poly, const TriangleMesh& mesh, const Eigen::VectorXd& values,
                 const char* name)
{
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->SetNumberOfTuples(mesh.faceCount());
  for (int f = 0; f < mesh.faceCount(); ++f)
  {
    a->SetValue(f, (values(mesh.F(f, 0)) + values(mesh.F(f, 1)) + values(mesh.F(f, 2))) / 3.0);
  }
  poly->GetCellData()->AddArray(a);
}

Eigen::Matrix<double, Eigen::Dynamic, 3>
meanOf(const std::vector<const Eigen::Matrix<double, Eigen::Dynamic, 3>*>& subjects)
{
  Eigen::Matrix<double, Eigen::Dynamic, 3> m =
      Eigen::Matrix<double, Eigen::Dynamic, 3>::Zero(subjects.front()->rows(), 3);
  for (const auto* s : subjects)
  {
    m += *s / static_cast<double>(subjects.size());
  }
  return m;
}

struct Labels
{
  std::vector<std::string> groups, pairs;
  std::vector<std::string> covariate; // the covariate column's cell per subject ("": none)
  bool covariateColumn = false;       // the table has the column
};

// The groups and pairs of the model's subjects: the model's own, or those of a subject table (read
// as TubularSSM reads it). A row whose id is no subject of the model is an error naming the row;
// a subject the table does not list keeps the model's labels.
Labels labelsFor(const ShapeModelFolder& model, const std::string& table,
                 const std::string& covariate)
{
  Labels labels{model.groups, model.pairs,
                std::vector<std::string>(static_cast<std::size_t>(model.subjectCount())), false};
  if (table.empty())
  {
    return labels;
  }
  const std::map<std::string, TableRow> rows = readSubjectTable(table);
  std::map<std::string, int> index;
  for (int i = 0; i < model.subjectCount(); ++i)
  {
    index[model.ids[i]] = i;
  }
  for (const auto& [id, row] : rows)
  {
    const auto it = index.find(id);
    if (it == index.end())
    {
      throw InvalidInputError("subject table '" + table + "', line " + std::to_string(row.line) +
                              ": subject '" + id + "' is not in the model (its subjects are " +
                              "named in model.vtp's " + arrays::SubjectIds + ")");
    }
    const auto cell = [&](const char* name, const std::string& fallback)
    {
      const auto c = row.cells.find(name);
      return c == row.cells.end() ? fallback : c->second;
    };
    labels.groups[it->second] = cell("group", labels.groups[it->second]);
    labels.pairs[it->second] = cell("pair", labels.pairs[it->second]);
    if (!covariate.empty() && row.cells.count(covariate))
    {
      labels.covariateColumn = true;
      labels.covariate[it->second] = row.cells.at(covariate);
    }
  }
  return labels;
}

// A round length of about a quarter of `extent` for a scale bar (1, 2 or 5 times a power of 10).
double roundScaleLength(double extent)
{
  const double target = std::max(extent / 4.0, 1e-6);
  const double power = std::pow(10.0, std::floor(std::log10(target)));
  for (const double step : {5.0, 2.0, 1.0})
  {
    if (step * power <= target)
    {
      return step * power;
    }
  }
  return power;
}

} // namespace

Eigen::Matrix3d covarianceGlyph(const Eigen::MatrixXd& covariances, int k)
{
  // Row k of the column-major n_p x 9 matrix is not contiguous: copy it first.
  const Eigen::Matrix<double, 1, 9> entries = covariances.row(k);
  const Eigen::Matrix3d C = Eigen::Map<const Eigen::Matrix3d>(entries.data());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(C);
  return eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal() *
         eig.eigenvectors().transpose();
}

AnalysisResult analyzeModel(const std::string& modelFolder, const AnalysisSettings& settings,
                            const std::string& outputFolder, const std::string& commandLine)
{
  const auto started = std::chrono::steady_clock::now();
  const auto say = [&](double f, const std::string& stage)
  {
    if (settings.progress)
    {
      settings.progress(f, stage);
    }
  };
  say(0.0, "reading the model");
  if (settings.pictures)
  {
    requireRendering();
  }
  if (!(settings.alpha > 0.0 && settings.alpha < 1.0))
  {
    throw InvalidInputError("the FDR level must lie in (0, 1)");
  }
  if (settings.test != "auto" && settings.test != "unpaired" && settings.test != "paired")
  {
    throw InvalidInputError("test '" + settings.test + "' is not one of auto, unpaired, paired");
  }
  ShapeModelFolder model = readShapeModelFolder(modelFolder);
  // A model built with Procrustes scaling is analysed as its modes see the subjects: shape
  // without size (each subject scaled about its landmarks' centroid).
  const bool scaled = model.scales.size() == model.subjectCount();
  std::vector<Eigen::RowVector3d> centres(model.subjectCount());
  if (scaled)
  {
    for (int i = 0; i < model.subjectCount(); ++i)
    {
      centres[i] = model.subjects[i].colwise().mean();
      const Eigen::Matrix<double, Eigen::Dynamic, 3> shape = shapeOf(model, i);
      model.subjects[i] = shape;
    }
  }
  const FolderLock lock(outputFolder, "TubularSSMAnalysis");
  checkOutputFolder(outputFolder, kMarker, "TubularSSMAnalysis",
                    {modelFolder, settings.subjectTable});
  const int ns = model.subjectCount();
  const Labels labels = labelsFor(model, settings.subjectTable, settings.covariate);
  if (!settings.covariate.empty() && settings.subjectTable.empty())
  {
    throw InvalidInputError("the covariate '" + settings.covariate +
                            "' is a column of the subject table: give the table (subjectTable)");
  }
  if (!settings.covariate.empty() && !labels.covariateColumn)
  {
    throw InvalidInputError("subject table '" + settings.subjectTable + "' has no column '" +
                            settings.covariate + "' (the covariate) for any subject of the model");
  }

  // The comparisons.
  std::set<std::string> present;
  for (const std::string& g : labels.groups)
  {
    if (!g.empty())
    {
      present.insert(g);
    }
  }
  std::vector<std::pair<std::string, std::string>> pairsOfGroups;
  if (!settings.groupA.empty() || !settings.groupB.empty())
  {
    for (const std::string& g : {settings.groupA, settings.groupB})
    {
      if (!present.count(g))
      {
        std::string list;
        for (const std::string& p : present)
        {
          list += (list.empty() ? "" : ", ") + p;
        }
        throw InvalidInputError(
            "group '" + g + "' has no subject in the model" +
            (list.empty() ? std::string(" (it has no groups)") : " (its groups: " + list + ")"));
      }
    }
    if (settings.groupA == settings.groupB)
    {
      throw InvalidInputError("groupA and groupB are both '" + settings.groupA + "'");
    }
    pairsOfGroups.emplace_back(settings.groupA, settings.groupB);
  }
  else
  {
    for (auto a = present.begin(); a != present.end(); ++a)
    {
      for (auto b = std::next(a); b != present.end(); ++b)
      {
        pairsOfGroups.emplace_back(*a, *b);
      }
    }
  }
  AnalysisResult result;
  result.subjects = ns;
  // Per comparison: its complete pairs (subject of A, subject of B), sorted by pair id.
  std::vector<std::vector<std::pair<int, int>>> pairsOf;
  for (const auto& [a, b] : pairsOfGroups)
  {
    Comparison c;
    c.a = a;
    c.b = b;
    std::vector<int> inA, inB;
    for (int i = 0; i < ns; ++i)
    {
      if (labels.groups[i] == a)
      {
        inA.push_back(i);
      }
      else if (labels.groups[i] == b)
      {
        inB.push_back(i);
      }
    }
    // Pairs: one subject of each group under one pair id.
    std::map<std::string, std::pair<int, int>> byPair;
    for (int i : inA)
    {
      if (!labels.pairs[i].empty())
      {
        byPair[labels.pairs[i]].first = i + 1;
      }
    }
    for (int i : inB)
    {
      if (!labels.pairs[i].empty())
      {
        byPair[labels.pairs[i]].second = i + 1;
      }
    }
    std::vector<std::pair<int, int>> complete;
    for (const auto& [id, p] : byPair)
    {
      if (p.first > 0 && p.second > 0)
      {
        complete.emplace_back(p.first - 1, p.second - 1);
      }
    }
    const bool allPaired = complete.size() == inA.size() && complete.size() == inB.size();
    c.paired =
        settings.test == "paired" || (settings.test == "auto" && allPaired && complete.size() >= 4);
    if (c.paired && complete.size() < 4)
    {
      throw InvalidInputError("the paired test of '" + a + "' and '" + b +
                              "' needs at least 4 "
                              "pairs (the pair column gives " +
                              std::to_string(complete.size()) + ")");
    }
    if (!c.paired && (inA.size() < 2 || inB.size() < 2 || inA.size() + inB.size() < 5))
    {
      throw InvalidInputError("comparing '" + a + "' (" + std::to_string(inA.size()) +
                              " subjects) with '" + b + "' (" + std::to_string(inB.size()) +
                              "): the test needs at least 2 in each group and 5 in all");
    }
    // Which test, and why, in words the report gives; the subjects a paired test leaves out.
    std::vector<std::string> unpaired;
    {
      std::set<int> inPairs;
      for (const auto& [i, j] : complete)
      {
        inPairs.insert(i);
        inPairs.insert(j);
      }
      for (const std::vector<int>* group : {&inA, &inB})
      {
        for (int i : *group)
        {
          if (!inPairs.count(i))
          {
            unpaired.push_back(model.ids[i]);
          }
        }
      }
    }
    const auto listed = [](const std::vector<std::string>& ids)
    {
      std::string text;
      for (std::size_t k = 0; k < ids.size() && k < 12; ++k)
      {
        text += (k ? ", " : "") + ids[k];
      }
      return text + (ids.size() > 12 ? ", ..." : "");
    };
    const std::string pairs =
        std::to_string(complete.size()) + " complete pair" + (complete.size() == 1 ? "" : "s");
    if (settings.test == "paired")
    {
      c.testReason = "paired, as asked (--test paired), on the " + pairs + " of the pair column";
    }
    else if (settings.test == "unpaired")
    {
      c.testReason = "unpaired, as asked (--test unpaired)";
    }
    else if (c.paired)
    {
      c.testReason = "paired (--test auto): every subject of both groups has its pair in the "
                     "other group (" +
                     pairs + ")";
    }
    else if (complete.empty())
    {
      c.testReason = "unpaired (--test auto): the subject table pairs no subject of one group "
                     "with one of the other";
    }
    else
    {
      c.testReason = "unpaired (--test auto): " + std::to_string(unpaired.size()) + " of the " +
                     std::to_string(inA.size() + inB.size()) +
                     " subjects have no pair in the other group (" + listed(unpaired) + ")" +
                     (complete.size() < 4
                          ? ", and a paired test needs at least 4 pairs"
                          : "; --test paired would test the " + pairs + " and leave those out");
    }
    if (c.paired)
    {
      c.leftOut = unpaired;
    }
    c.na = c.paired ? static_cast<int>(complete.size()) : static_cast<int>(inA.size());
    c.nb = c.paired ? static_cast<int>(complete.size()) : static_cast<int>(inB.size());
    c.file = "groups-" + fileSafe(a) + "-vs-" + fileSafe(b) + ".vtp";
    result.comparisons.push_back(c);
    pairsOf.push_back(complete);
  }

  // Group tests.
  const int nc = static_cast<int>(result.comparisons.size());
  std::vector<Eigen::Matrix<double, Eigen::Dynamic, 3>> meanA(nc), meanB(nc);
  for (int ci = 0; ci < nc; ++ci)
  {
    Comparison& c = result.comparisons[ci];
    stats::PermutationSettings ps;
    ps.permutations = settings.permutations;
    ps.seed = settings.seed;
    ps.threads = settings.threads;
    ps.keepGoing = settings.keepGoing;
    const double begin = 0.05 + 0.45 * ci / std::max(1, nc), end = 0.05 + 0.45 * (ci + 1) / nc;
    ps.progress = [&, begin, end](double f, const std::string& stage)
    { say(begin + (end - begin) * f, c.a + " vs " + c.b + ": " + stage); };
    std::vector<const Eigen::Matrix<double, Eigen::Dynamic, 3>*> xa, xb;
    if (c.paired)
    {
      std::vector<stats::LandmarkSet> x, y;
      for (const auto& [i, j] : pairsOf[ci])
      {
        x.push_back(model.subjects[i]);
        y.push_back(model.subjects[j]);
        xa.push_back(&model.subjects[i]);
        xb.push_back(&model.subjects[j]);
      }
      c.test = stats::pairedTest(x, y, ps);
    }
    else
    {
      std::vector<stats::LandmarkSet> subjects;
      std::vector<char> inX;
      for (int i = 0; i < ns; ++i)
      {
        if (labels.groups[i] == c.a || labels.groups[i] == c.b)
        {
          subjects.push_back(model.subjects[i]);
          inX.push_back(labels.groups[i] == c.a ? 1 : 0);
          (labels.groups[i] == c.a ? xa : xb).push_back(&model.subjects[i]);
        }
      }
      c.test = stats::unpairedTest(subjects, inX, ps);
    }
    c.fdr = stats::benjaminiHochberg(c.test.p, settings.alpha);
    meanA[ci] = meanOf(xa);
    meanB[ci] = meanOf(xb);
  }

  // Shape against the covariate.
  if (!settings.covariate.empty())
  {
    CovariateRegression r;
    r.name = settings.covariate;
    std::vector<stats::LandmarkSet> with;
    std::vector<double> values;
    for (int i = 0; i < ns; ++i)
    {
      const std::string& cell = labels.covariate[i];
      char* end = nullptr;
      const double v = cell.empty() ? 0.0 : std::strtod(cell.c_str(), &end);
      if (cell.empty() || !end || *end || !std::isfinite(v))
      {
        r.leftOut.push_back(model.ids[i]);
        continue;
      }
      with.push_back(model.subjects[i]);
      values.push_back(v);
    }
    r.subjects = static_cast<int>(values.size());
    if (r.subjects < 5)
    {
      throw InvalidInputError("the covariate '" + r.name + "' has a number for " +
                              std::to_string(r.subjects) + " of the " + std::to_string(ns) +
                              " subjects; a regression needs at least 5");
    }
    stats::PermutationSettings ps;
    ps.permutations = settings.permutations;
    ps.seed = settings.seed;
    ps.keepGoing = settings.keepGoing;
    ps.progress = [&](double f, const std::string& stage) { say(0.48 + 0.02 * f, stage); };
    try
    {
      r.test = stats::covariateTest(
          with, Eigen::Map<const Eigen::VectorXd>(values.data(), r.subjects), ps);
    }
    catch (const InvalidInputError& error)
    {
      throw InvalidInputError("the covariate '" + r.name + "': " + error.what());
    }
    r.fdr = stats::benjaminiHochberg(r.test.p, settings.alpha);
    r.file = "covariate-" + fileSafe(r.name) + ".vtp";
    result.covariate = r;
  }

  // Quality.
  if (settings.quality)
  {
    stats::QualityInput input;
    input.landmarks = model.subjects;
    input.faces = model.mean.F;
    for (int i = 0; i < ns; ++i)
    {
      TriangleMesh surface = subjectSurface(model, i);
      if (scaled)
      {
        surface.V = ((surface.V.rowwise() - centres[i]) * model.scales(i)).rowwise() + centres[i];
      }
      input.surfaces.push_back(surface);
    }
    stats::QualitySettings qs;
    qs.maxModes = settings.maxModes;
    qs.samples = settings.samples;
    qs.seed = settings.seed;
    qs.threads = settings.threads;
    qs.keepGoing = settings.keepGoing;
    qs.progress = [&](double f, const std::string& stage) { say(0.5 + 0.35 * f, stage); };
    result.quality = stats::modelQuality(input, qs);
  }

  // Landmark covariance (Eqs. 5.14-5.15).
  const int np = model.landmarkCount();
  Eigen::MatrixXd covariance(np, 9);
  Eigen::VectorXd frobenius(np);
  {
    std::vector<const Eigen::Matrix<double, Eigen::Dynamic, 3>*> all;
    for (const auto& s : model.subjects)
    {
      all.push_back(&s);
    }
    const Eigen::Matrix<double, Eigen::Dynamic, 3> mean = meanOf(all);
    for (int k = 0; k < np; ++k)
    {
      Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
      for (const auto& s : model.subjects)
      {
        const Eigen::Vector3d d = (s.row(k) - mean.row(k)).transpose();
        C += d * d.transpose() / (ns - 1.0);
      }
      covariance.row(k) = Eigen::Map<const Eigen::Matrix<double, 1, 9>>(C.data());
      frobenius(k) = C.norm();
    }
  }

  // The files.
  say(0.85, "writing the report");
  StagedFolder staged(outputFolder, kMarker, "TubularSSMAnalysis");
  std::vector<std::string> pictures;
  if (settings.quality)
  {
    std::string csv = "modes,compactness,compactness_se,compactness_fraction,reconstruction_mm,"
                      "reconstruction_se,generalization_mm,generalization_se,specificity_mm,"
                      "specificity_se\n";
    for (const stats::QualityRow& r : result.quality)
    {
      csv += std::to_string(r.modes) + "," + csvNumber(r.compactness) + "," +
             csvNumber(r.compactnessSe) + "," + csvNumber(r.compactnessFraction) + "," +
             csvNumber(r.reconstruction) + "," + csvNumber(r.reconstructionSe) + "," +
             csvNumber(r.generalization) + "," + csvNumber(r.generalizationSe) + "," +
             csvNumber(r.specificity) + "," + csvNumber(r.specificitySe) + "\n";
    }
    writeFileAtomically(staged.file("quality.csv"), {csv});
  }
  for (int ci = 0; ci < nc; ++ci)
  {
    const Comparison& c = result.comparisons[ci];
    vtkSmartPointer<vtkPolyData> poly = meanSurface(model, model.mean.V);
    addPointArray(poly, "HotellingT2", c.test.statistic);
    addPointArray(poly, "PValue", c.test.p);
    addPointArray(poly, "PValueCorrected", c.fdr.q);
    Eigen::VectorXd significant(np);
    for (int k = 0; k < np; ++k)
    {
      significant(k) = c.fdr.significant[k];
    }
    addPointArray(poly, "Significant", significant);
    addPointArray(poly, "MeanDifference", meanA[ci] - meanB[ci]);
    addPointArray(poly, "MeanDifferenceMagnitude", (meanA[ci] - meanB[ci]).rowwise().norm());
    writeSurface(poly, staged.file(c.file));
    if (ci == 0)
    {
      writeSurface(poly, staged.file("groups.vtp"));
    }
  }
  if (result.covariate)
  {
    const CovariateRegression& r = *result.covariate;
    vtkSmartPointer<vtkPolyData> poly = meanSurface(model, model.mean.V);
    addPointArray(poly, "Slope", r.test.slope);
    addPointArray(poly, "RSquared", r.test.rSquared);
    addPointArray(poly, "PValue", r.test.p);
    addPointArray(poly, "PValueCorrected", r.fdr.q);
    Eigen::VectorXd significant(np);
    for (int k = 0; k < np; ++k)
    {
      significant(k) = r.fdr.significant[k];
    }
    addPointArray(poly, "Significant", significant);
    writeSurface(poly, staged.file(r.file));
  }
  {
    vtkSmartPointer<vtkPolyData> poly = meanSurface(model, model.mean.V);
    addPointArray(poly, "CovarianceFrobenius", frobenius);
    addPointArray(poly, "Covariance", covariance);
    writeSurface(poly, staged.file("covariance.vtp"));
  }
  std::map<std::string, vtkSmartPointer<vtkPolyData>> modeSurfaces; // by file name
  const int shapeModes =
      std::min<int>(settings.shapeModes, static_cast<int>(model.variances.size()));
  for (int j = 1; j <= shapeModes; ++j)
  {
    vtkDataArray* mode = model.model->GetPointData()->GetArray(
        (std::string(arrays::ModePrefix) + std::to_string(j)).c_str());
    if (!mode)
    {
      continue;
    }
    for (const double sd : {-3.0, 3.0})
    {
      Eigen::Matrix<double, Eigen::Dynamic, 3> p = model.mean.V;
      for (int k = 0; k < np; ++k)
      {
        for (int c = 0; c < 3; ++c)
        {
          p(k, c) += sd * mode->GetComponent(k, c);
        }
      }
      const std::string file =
          "mode-" + std::to_string(j) + (sd < 0 ? "-minus" : "-plus") + "3sd.vtp";
      modeSurfaces[file] = meanSurface(model, p);
      writeSurface(modeSurfaces[file], staged.file(file));
    }
  }

  // Each picture is drawn in a child process: a renderer that aborts (VTK does when the display
  // goes away) loses that picture, never the tables and fields above.
  std::vector<std::string> failedPictures;
  const auto drawPicture = [&](const std::string& name, const std::function<void()>& draw)
  {
    const std::string why = drawInChildProcess(draw);
    if (why.empty())
    {
      pictures.push_back(name);
    }
    else
    {
      failedPictures.push_back(name + ": " + why);
    }
  };
  if (settings.pictures)
  {
    say(0.9, "drawing the pictures");
    if (settings.quality && !result.quality.empty())
    {
      std::vector<double> m, rec, gen, spec, frac;
      for (const stats::QualityRow& r : result.quality)
      {
        m.push_back(r.modes);
        rec.push_back(r.reconstruction);
        gen.push_back(r.generalization);
        spec.push_back(r.specificity);
        frac.push_back(100.0 * r.compactnessFraction);
      }
      drawPicture("quality.png",
                  [&]
                  {
                    renderLineChart({{"reconstruction", m, rec, paletteColour(0), false, true},
                                     {"generalization", m, gen, paletteColour(1), false, true},
                                     {"specificity", m, spec, paletteColour(2), true, true}},
                                    "Model quality (mean surface distance)", "modes", "mm", 900,
                                    560, staged.file("quality.png"));
                  });
      drawPicture("compactness.png",
                  [&]
                  {
                    renderLineChart({{"compactness", m, frac, paletteColour(5), false, true}},
                                    "Compactness (cumulative variance)", "modes",
                                    "% of the variance", 900, 480, staged.file("compactness.png"));
                  });
    }
    const int pairModes = std::min<int>(5, static_cast<int>(model.coefficients.cols()));
    if (pairModes >= 2)
    {
      std::map<std::string, int> index;
      std::vector<PointGroup> groups;
      for (int i = 0; i < ns; ++i)
      {
        const std::string g = labels.groups[i].empty() ? "(no group)" : labels.groups[i];
        if (!index.count(g))
        {
          index[g] = static_cast<int>(groups.size());
          groups.push_back({g, {}, paletteColour(static_cast<int>(groups.size()))});
        }
        std::vector<double> b(pairModes);
        for (int j = 0; j < pairModes; ++j)
        {
          b[j] = model.coefficients(i, j);
        }
        groups[index[g]].points.push_back(b);
      }
      std::vector<std::string> axes;
      for (int j = 0; j < pairModes; ++j)
      {
        axes.push_back("mode " + std::to_string(j + 1) + " (SD)");
      }
      drawPicture("shape-space.png",
                  [&]
                  {
                    renderPairPlots(groups, axes, "Subjects in the shape space", 1100, 1100,
                                    staged.file("shape-space.png"));
                  });
    }
    SurfaceCamera camera; // anterior view
    // A binary map's two colours, and the mean unfolded once: every flat map of the report is
    // this 2 pi x h rectangle (the virtual dissection's rendering of the cylinder domain) with
    // its own cell arrays, its axes in the units a plate region is given in and the ends and
    // angle 0 named on the mean.
    const std::vector<ColourCategory> significance = {{0.0, "not significant", {0.78, 0.78, 0.78}},
                                                      {1.0, "significant", {0.85, 0.12, 0.1}}};
    std::optional<FlatMesh> meanFlat;
    Eigen::MatrixX3d meanFlatNormals, meanFlatShading;
    const auto flatModelOf = [&](vtkPolyData* arrays)
    {
      if (!meanFlat)
      {
        CylindricalMap map;
        map.uv = model.parameters;
        map.length = model.length;
        map.method = "correspondence";
        meanFlat = unfoldToRectangle(model.mean, map);
        meanFlatNormals = flatSurfaceNormals(*meanFlat, vertexNormals(model.mean));
        meanFlatShading =
            centrelineViewNormals(*meanFlat, meanFlatNormals, computeCentreline(model.mean, map));
      }
      return flatPolyData(*meanFlat, meanFlatShading, meanFlatNormals, arrays, 1.0);
    };
    ModelOrientation orientation = modelOrientation(model);
    if (std::find(model.sides.begin(), model.sides.end(), "L") != model.sides.end())
    {
      orientation.angleZero += " (left subjects mirrored)";
    }
    // Panels shaped as the mean is seen (a femur stands, a clavicle lies), so that it fills
    // them; the orientation, a scale bar and the mirroring of left subjects said on them.
    const Eigen::Vector3d extent =
        model.mean.V.colwise().maxCoeff() - model.mean.V.colwise().minCoeff();
    const bool standing = extent(2) > std::max(extent(0), 1e-9) * 1.2;
    const int modeWidth = standing ? 1350 : 1800, modeHeight = standing ? 1000 : 560;
    const bool anyLeft =
        std::find(model.sides.begin(), model.sides.end(), "L") != model.sides.end();
    const std::string view =
        std::string("anterior view: superior up, the subject's right on the left") +
        (anyLeft ? "; left subjects mirrored into right ones" : "");
    const double scaleLength =
        roundScaleLength(standing ? extent(2) : std::max(extent(0), extent(1)));
    // The correspondence, subject by subject: each subject's landmarks coloured by their place
    // on the grid (hue: the angle; alternate bands of rings: the axial position), so that a
    // landmark that lands elsewhere on one subject shows as a colour out of place. Six subjects a
    // picture, in their true size, each in the model frame.
    {
      int around = 1;
      while (around < np && model.parameters(around, 1) == model.parameters(0, 1))
      {
        ++around;
      }
      const int bands = std::max(1, (np / around) / 10);
      vtkNew<vtkUnsignedCharArray> colours;
      colours->SetName("Colour");
      colours->SetNumberOfComponents(3);
      colours->SetNumberOfTuples(model.mean.faceCount());
      for (int f = 0; f < model.mean.faceCount(); ++f)
      {
        const int k = model.mean.F(f, 0);
        const int i = k % around, j = k / around;
        double rgb[3];
        vtkMath::HSVToRGB(static_cast<double>(i) / around, (j / bands) % 2 ? 0.55 : 0.9,
                          (j / bands) % 2 ? 0.95 : 0.75, rgb, rgb + 1, rgb + 2);
        const unsigned char c[3] = {static_cast<unsigned char>(255 * rgb[0]),
                                    static_cast<unsigned char>(255 * rgb[1]),
                                    static_cast<unsigned char>(255 * rgb[2])};
        colours->SetTypedTuple(f, c);
      }
      const int perPicture = 6;
      for (int first = 0, picture = 1; first < ns; first += perPicture, ++picture)
      {
        std::vector<SurfacePanel> panels;
        for (int i = first; i < std::min(ns, first + perPicture); ++i)
        {
          TriangleMesh subject = model.mean;
          subject.V = model.subjects[i];
          if (scaled)
          {
            subject.V =
                ((subject.V.rowwise() - centres[i]) / model.scales(i)).rowwise() + centres[i];
          }
          vtkSmartPointer<vtkPolyData> poly = toPolyData(subject);
          poly->GetCellData()->AddArray(colours);
          SurfacePanel panel;
          panel.surface = poly;
          panel.cellArray = "Colour";
          panel.directColours = true;
          panel.title = model.ids[i] + (model.sides[i] == "L" ? " (left, mirrored)" : "");
          panels.push_back(panel);
        }
        const std::string name = "correspondence-" + std::to_string(picture) + ".png";
        drawPicture(name,
                    [&]
                    {
                      renderSurfacePanels(panels, 300 * static_cast<int>(panels.size()),
                                          standing ? 700 : 420, staged.file(name), camera);
                    });
      }
    }
    for (int j = 1; j <= shapeModes; ++j)
    {
      std::vector<SurfacePanel> panels;
      double largest = 1e-9;
      for (const char* which : {"minus", "plus"})
      {
        const vtkSmartPointer<vtkPolyData>& surface =
            modeSurfaces.at("mode-" + std::to_string(j) + "-" + which + "3sd.vtp");
        for (vtkIdType k = 0; k < surface->GetNumberOfPoints(); ++k)
        {
          largest = std::max(
              largest,
              (Eigen::Vector3d(surface->GetPoint(k)) - model.mean.V.row(k).transpose()).norm());
        }
      }
      for (const char* which : {"minus", "", "plus"})
      {
        SurfacePanel panel;
        if (!*which)
        {
          panel.surface = texturedDisplayCopy(meanSurface(model, model.mean.V));
          panel.isoLines = true;
          panel.title = "mean";
          panel.scaleBar = scaleLength;
        }
        else
        {
          // Coloured by how far each part lies from the mean (mm).
          vtkSmartPointer<vtkPolyData> surface =
              modeSurfaces.at("mode-" + std::to_string(j) + "-" + which + "3sd.vtp");
          TriangleMesh shape = model.mean;
          for (int k = 0; k < np; ++k)
          {
            shape.V.row(k) = Eigen::Vector3d(surface->GetPoint(k)).transpose();
          }
          vtkSmartPointer<vtkPolyData> poly = toPolyData(shape);
          addCellMean(poly, shape, (shape.V - model.mean.V).rowwise().norm(), "Displacement");
          panel.surface = poly;
          panel.cellArray = "Displacement";
          panel.colorBarTitle = "distance from the mean (mm)";
          panel.range = {0.0, largest};
          panel.title =
              "mode " + std::to_string(j) + (std::string(which) == "minus" ? " -3 SD" : " +3 SD");
        }
        panel.subtitle = view;
        panels.push_back(panel);
      }
      const std::string name = "mode-" + std::to_string(j) + ".png";
      drawPicture(
          name,
          [&] { renderSurfacePanels(panels, modeWidth, modeHeight, staged.file(name), camera); });
    }
    {
      vtkSmartPointer<vtkPolyData> poly = toPolyData(model.mean);
      addCellMean(poly, model.mean, frobenius, "CovarianceFrobenius");
      SurfacePanel panel;
      panel.surface = poly;
      panel.cellArray = "CovarianceFrobenius";
      panel.colorBarTitle = "landmark covariance, Frobenius norm (mm^2)";
      panel.title = "Variability of each landmark";
      // The covariance tensors as 1 SD ellipsoids at about 150 landmarks, on the mean.
      vtkNew<vtkPoints> centres;
      vtkNew<vtkDoubleArray> tensors;
      tensors->SetNumberOfComponents(9);
      const int stride = std::max(4, np / 150); // about 150 ellipsoids
      for (int k = 0; k < np; k += stride)
      {
        const Eigen::Matrix3d root = covarianceGlyph(covariance, k);
        centres->InsertNextPoint(model.mean.V(k, 0), model.mean.V(k, 1), model.mean.V(k, 2));
        tensors->InsertNextTuple(root.data());
      }
      vtkNew<vtkPolyData> at;
      at->SetPoints(centres);
      at->GetPointData()->SetTensors(tensors);
      vtkNew<vtkSphereSource> sphere;
      sphere->SetThetaResolution(12);
      sphere->SetPhiResolution(8);
      vtkNew<vtkTensorGlyph> glyphs;
      glyphs->SetInputData(at);
      glyphs->SetSourceConnection(sphere->GetOutputPort());
      glyphs->ExtractEigenvaluesOn();
      double largestSd = 1e-12;
      for (int k = 0; k < np; k += stride)
      {
        largestSd = std::max(largestSd, std::sqrt(frobenius(k)));
      }
      const double diagonal =
          (model.mean.V.colwise().maxCoeff() - model.mean.V.colwise().minCoeff()).norm();
      // Scaled so that the largest ellipsoid's radius is a 20th of the mean's size.
      const double exaggeration = diagonal / 20.0 / largestSd;
      glyphs->SetScaleFactor(2.0 * exaggeration); // the unit sphere has diameter 1
      glyphs->ColorGlyphsOff();
      glyphs->Update();
      vtkNew<vtkAppendPolyData> both;
      both->AddInputData(colouredCopy(toPolyData(model.mean), {225, 220, 205}));
      both->AddInputData(colouredCopy(glyphs->GetOutput(), paletteColour(0)));
      both->Update();
      SurfacePanel tensorPanel;
      tensorPanel.surface = both->GetOutput();
      tensorPanel.cellArray = "Colour";
      tensorPanel.directColours = true;
      std::ostringstream factor;
      factor << std::setprecision(2) << exaggeration;
      tensorPanel.title = "Landmark covariance: 1 SD ellipsoids, scaled x" + factor.str();
      drawPicture("covariance.png",
                  [&] {
                    renderSurfacePanels({panel, tensorPanel}, 1800, 620,
                                        staged.file("covariance.png"), camera);
                  });
    }
    for (int ci = 0; ci < nc; ++ci)
    {
      const Comparison& c = result.comparisons[ci];
      vtkSmartPointer<vtkPolyData> poly = toPolyData(model.mean);
      Eigen::VectorXd logq = (-c.fdr.q.array().max(1e-300).log10()).matrix();
      addCellMean(poly, model.mean, logq, "Log10Q");
      Eigen::VectorXd significant(np);
      for (int k = 0; k < np; ++k)
      {
        significant(k) = c.fdr.significant[k];
      }
      addCellMean(poly, model.mean, significant, "Significant");
      const Eigen::VectorXd difference = (meanA[ci] - meanB[ci]).rowwise().norm();
      addCellMean(poly, model.mean, difference, "MeanDifferenceMm");
      Eigen::VectorXd logp = (-c.test.p.array().max(1e-300).log10()).matrix();
      addCellMean(poly, model.mean, logp, "Log10P");
      SurfacePanel qPanel;
      qPanel.surface = poly;
      qPanel.cellArray = "Log10Q";
      qPanel.colorBarTitle = "-log10 q (FDR-adjusted p)";
      qPanel.range = {0.0, std::max(2.0, logq.maxCoeff())};
      qPanel.title = c.a + " vs " + c.b + (c.paired ? " (paired)" : "");
      qPanel.subtitle = view;
      SurfacePanel sPanel = qPanel;
      sPanel.cellArray = "Significant";
      sPanel.colorBarTitle = "at FDR " + fixedNumber(settings.alpha, 2);
      sPanel.range = {0.0, 1.0};
      // A binary map: two colours and a legend naming them, not a colour scale.
      sPanel.categories = significance;
      sPanel.title = std::to_string(c.fdr.discoveries) + " of " + std::to_string(np) +
                     " landmarks significant";
      // How far the group means lie apart, in mm, where they differ.
      SurfacePanel dPanel = qPanel;
      dPanel.cellArray = "MeanDifferenceMm";
      dPanel.colorBarTitle = "|mean " + c.a + " - mean " + c.b + "| (mm)";
      dPanel.range = {0.0, std::max(1e-6, difference.maxCoeff())};
      dPanel.title = "distance between the group means";
      dPanel.scaleBar = scaleLength;
      SurfacePanel pPanel = qPanel;
      pPanel.cellArray = "Log10P";
      pPanel.colorBarTitle = "-log10 p (uncorrected)";
      pPanel.range = {0.0, std::max(2.0, logp.maxCoeff())};
      pPanel.title = "uncorrected p (before the FDR)";
      const std::string name = "pvalues-" + fileSafe(c.a) + "-vs-" + fileSafe(c.b) + ".png";
      drawPicture(name,
                  [&]
                  {
                    renderSurfacePanels({qPanel, sPanel, dPanel, pPanel}, standing ? 1800 : 2200,
                                        standing ? 1000 : 600, staged.file(name), camera);
                  });
      // The same maps on the flat 2 pi x h view of the mean.
      vtkSmartPointer<vtkPolyData> flatModel = flatModelOf(poly);
      FlatPanel qFlat;
      qFlat.flat = flatModel;
      qFlat.overlay = "Log10Q";
      qFlat.colorBarTitle = qPanel.colorBarTitle;
      qFlat.range = qPanel.range;
      qFlat.title = c.a + " vs " + c.b + ", unfolded";
      qFlat.axes = true;
      qFlat.bottomEnd = orientation.bottomEnd;
      qFlat.topEnd = orientation.topEnd;
      qFlat.angleZero = orientation.angleZero;
      FlatPanel sFlat = qFlat;
      sFlat.overlay = "Significant";
      sFlat.colorBarTitle = sPanel.colorBarTitle;
      sFlat.range = {0.0, 1.0};
      sFlat.categories = sPanel.categories;
      sFlat.title = sPanel.title;
      FlatPanel dFlat = qFlat;
      dFlat.overlay = "MeanDifferenceMm";
      dFlat.colorBarTitle = dPanel.colorBarTitle;
      dFlat.range = dPanel.range;
      dFlat.title = dPanel.title;
      const std::string flatName =
          "pvalues-" + fileSafe(c.a) + "-vs-" + fileSafe(c.b) + "-flat.png";
      drawPicture(flatName,
                  [&] {
                    renderFlatViews({qFlat, sFlat, dFlat}, 620, 900, staged.file(flatName));
                  });
    }
    // The covariate's maps: how far each part moves per unit, what fraction of its variance that
    // explains, and where it is significant, in 3D and on the flat map.
    if (result.covariate)
    {
      const CovariateRegression& r = *result.covariate;
      vtkSmartPointer<vtkPolyData> poly = toPolyData(model.mean);
      const Eigen::VectorXd slope = r.test.slope.rowwise().norm();
      addCellMean(poly, model.mean, slope, "SlopeMm");
      addCellMean(poly, model.mean, r.test.rSquared, "RSquared");
      Eigen::VectorXd significant(np);
      for (int k = 0; k < np; ++k)
      {
        significant(k) = r.fdr.significant[k];
      }
      addCellMean(poly, model.mean, significant, "Significant");
      SurfacePanel slopePanel;
      slopePanel.surface = poly;
      slopePanel.cellArray = "SlopeMm";
      slopePanel.colorBarTitle = "|slope| (mm per unit of " + r.name + ")";
      slopePanel.range = {0.0, std::max(1e-9, slope.maxCoeff())};
      slopePanel.title =
          "shape against " + r.name + " (" + std::to_string(r.subjects) + " subjects)";
      slopePanel.subtitle = view;
      slopePanel.scaleBar = scaleLength;
      SurfacePanel rPanel = slopePanel;
      rPanel.cellArray = "RSquared";
      rPanel.colorBarTitle = "R squared";
      rPanel.range = {0.0, 1.0};
      rPanel.title = "fraction of the variance explained";
      rPanel.scaleBar = 0.0;
      SurfacePanel sPanel = rPanel;
      sPanel.cellArray = "Significant";
      sPanel.colorBarTitle = "at FDR " + fixedNumber(settings.alpha, 2);
      sPanel.categories = significance;
      sPanel.title = std::to_string(r.fdr.discoveries) + " of " + std::to_string(np) +
                     " landmarks significant";
      const std::string name = "covariate-" + fileSafe(r.name) + ".png";
      drawPicture(name,
                  [&]
                  {
                    renderSurfacePanels({slopePanel, rPanel, sPanel}, standing ? 1500 : 1800,
                                        standing ? 1000 : 560, staged.file(name), camera);
                  });
      vtkSmartPointer<vtkPolyData> flatModel = flatModelOf(poly);
      std::vector<FlatPanel> flats;
      for (const SurfacePanel* p : {&slopePanel, &rPanel, &sPanel})
      {
        FlatPanel f;
        f.flat = flatModel;
        f.overlay = p->cellArray;
        f.colorBarTitle = p->colorBarTitle;
        f.range = p->range;
        f.categories = p->categories;
        f.title = p->title;
        f.axes = true;
        f.bottomEnd = orientation.bottomEnd;
        f.topEnd = orientation.topEnd;
        f.angleZero = orientation.angleZero;
        flats.push_back(f);
      }
      const std::string flatName = "covariate-" + fileSafe(r.name) + "-flat.png";
      drawPicture(flatName, [&] { renderFlatViews(flats, 620, 900, staged.file(flatName)); });
    }
  }

  // Summary and index.
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  nlohmann::json summary = {{"module", "TubularSSMAnalysis"},
                            {"modelFolder", modelFolder},
                            {"subjects", ns},
                            {"landmarks", np},
                            {"permutations", settings.permutations},
                            {"alpha", settings.alpha},
                            {"seed", settings.seed},
                            {"command", commandLine},
                            {"seconds", seconds}};
  nlohmann::json comparisons = nlohmann::json::array();
  for (const Comparison& c : result.comparisons)
  {
    comparisons.push_back({{"groups", {c.a, c.b}},
                           {"paired", c.paired},
                           {"statistic", c.paired ? "paired Hotelling T2 of the differences"
                                                  : "two-sample Hotelling T2, Welch form "
                                                    "(each group's own covariance)"},
                           {"testReason", c.testReason},
                           {"leftOut", c.leftOut},
                           {"subjects", {c.na, c.nb}},
                           {"labellings", c.test.labellings},
                           {"exact", c.test.exact},
                           {"discoveries", c.fdr.discoveries},
                           {"file", c.file}});
  }
  summary["comparisons"] = comparisons;
  if (result.covariate)
  {
    const CovariateRegression& r = *result.covariate;
    summary["covariate"] = {{"name", r.name},
                            {"subjects", r.subjects},
                            {"leftOut", r.leftOut},
                            {"permutations", r.test.permutations},
                            {"discoveries", r.fdr.discoveries},
                            {"largestRSquared", r.test.rSquared.maxCoeff()},
                            {"file", r.file}};
  }
  summary["picturesNotDrawn"] = failedPictures;
  writeFileAtomically(staged.file("summary.json"), {summary.dump(2) + "\n"});

  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>Shape model analysis"
       << "</title><style>body{font-family:sans-serif;max-width:1200px;margin:2em auto}"
       << "table{border-collapse:collapse}td,th{border:1px solid #bbb;padding:3px 8px;"
       << "text-align:right}img{max-width:100%}</style></head><body>\n"
       << "<h1>Shape model analysis</h1>\n<p>Model <code>" << htmlEscaped(modelFolder)
       << "</code>: " << ns << " subjects, " << np << " landmarks, " << model.variances.size()
       << " modes, mean length h = " << fixedNumber(model.length, 3) << ".</p>\n";
  if (!commandLine.empty())
  {
    html << "<p>Command: <code>" << htmlEscaped(commandLine) << "</code></p>\n";
  }
  if (scaled)
  {
    html << "<p><b>Shape without size.</b> The model was built with Procrustes scaling: each "
         << "subject's landmarks were scaled about their centroid to the mean centroid size "
         << "(scale factors " << fixedNumber(model.scales.minCoeff(), 3) << " to "
         << fixedNumber(model.scales.maxCoeff(), 3) << "), so the modes, group differences and "
         << "regressions here are of shape alone; each subject's size is in the model's "
         << "scores.csv (centroid_size_mm).</p>\n";
  }
  // What the model's own run warned about (end orders too close to call, levels that did not
  // proceed, outliers, repairs that dropped a part): whoever reads the report should know.
  {
    std::ifstream in((fs::path(modelFolder) / "summary.json").string());
    const nlohmann::json built = nlohmann::json::parse(in, nullptr, false);
    if (built.is_object() && built.contains("warnings") && built["warnings"].is_array() &&
        !built["warnings"].empty())
    {
      html << "<h2>About the model</h2>\n<p>Its TubularSSM run warned:</p><ul>\n";
      // (Outliers are among these warnings; the table below gives every subject's distance.)
      for (const auto& w : built["warnings"])
      {
        if (w.is_string())
        {
          html << "<li>" << htmlEscaped(w.get<std::string>()) << "</li>\n";
        }
      }
      html << "</ul>\n";
    }
  }
  // Each subject's leave-one-out Mahalanobis distance against the limit that 99.9 % of such a
  // population stays within, as the model's run measured it: the outliers named.
  {
    std::ifstream in((fs::path(modelFolder) / "summary.json").string());
    const nlohmann::json built = nlohmann::json::parse(in, nullptr, false);
    if (built.is_object() && built.contains("subjects") && built["subjects"].is_object())
    {
      std::ostringstream rows;
      int outliers = 0, listed = 0;
      for (const std::string& id : model.ids)
      {
        const nlohmann::json& s = built["subjects"].value(id, nlohmann::json::object());
        if (!s.is_object() || !s.contains("outlier") || !s["outlier"].is_object())
        {
          continue;
        }
        const nlohmann::json& o = s["outlier"];
        const bool out = o.value("outlier", false);
        outliers += out ? 1 : 0;
        ++listed;
        rows << "<tr><td>" << htmlEscaped(id) << "</td><td>"
             << fixedNumber(o.value("mahalanobisLeaveOneOut", 0.0), 2) << "</td><td>"
             << fixedNumber(o.value("limit", 0.0), 2) << "</td><td>"
             << (out ? "<b>outlier</b>" : "") << "</td></tr>\n";
      }
      if (listed > 0)
      {
        html << "<h2>Subjects far from the others</h2>\n<p>" << outliers << " of " << listed
             << " subjects lie outside the distance that 99.9 % of such a population stays "
             << "within (each subject's Mahalanobis distance from the model of the others). "
             << "The <code>correspondence-*.png</code> pictures show each subject's landmarks "
             << "coloured by their place on the grid: a colour out of place is a landmark "
             << "that lands elsewhere.</p>\n<table><tr><th>subject</th><th>distance (SD)</th>"
             << "<th>limit</th><th></th></tr>\n"
             << rows.str() << "</table>\n";
      }
    }
  }
  if (settings.quality)
  {
    html << "<h2>Model quality (<a href=\"quality.csv\">quality.csv</a>)</h2>\n<p>Compactness "
         << "per landmark (mm&sup2;); reconstruction, generalization (leave-one-out) and "
         << "specificity (" << settings.samples << " random instances) as area-weighted mean "
         << "distances to the subjects' own surfaces (mm), each &plusmn; its standard error."
         << "</p>\n<table><tr><th>modes</th><th>compactness</th><th>% of variance</th>"
         << "<th>reconstruction</th><th>generalization</th><th>specificity</th></tr>\n";
    for (const stats::QualityRow& r : result.quality)
    {
      html << "<tr><td>" << r.modes << "</td><td>" << fixedNumber(r.compactness) << " &plusmn; "
           << fixedNumber(r.compactnessSe) << "</td><td>"
           << fixedNumber(100 * r.compactnessFraction, 1) << "</td><td>"
           << fixedNumber(r.reconstruction, 3) << " &plusmn; " << fixedNumber(r.reconstructionSe, 3)
           << "</td><td>" << fixedNumber(r.generalization, 3) << " &plusmn; "
           << fixedNumber(r.generalizationSe, 3) << "</td><td>" << fixedNumber(r.specificity, 3)
           << " &plusmn; " << fixedNumber(r.specificitySe, 3) << "</td></tr>\n";
    }
    html << "</table>\n";
  }
  html << "<h2>Group differences</h2>\n";
  if (result.comparisons.empty())
  {
    html << "<p>The model's subjects carry fewer than two groups: no comparison.</p>\n";
  }
  for (const Comparison& c : result.comparisons)
  {
    // Exact: with groups of one size a labelling and its complement give the same T², so no
    // p can be below 2 / L (the paired enumeration already leaves out the global swap).
    const double floorP = c.test.exact ? (!c.paired && c.na == c.nb ? 2.0 : 1.0) / c.test.labellings
                                       : 1.0 / (c.test.labellings + 1.0);
    html << "<p><b>" << htmlEscaped(c.a) << " vs " << htmlEscaped(c.b) << "</b>: "
         << (c.paired ? "paired Hotelling T&sup2; on " + std::to_string(c.na) + " pairs"
                      : "two-sample Hotelling T&sup2; in the Welch form (each group's own "
                        "covariance, S<sub>A</sub>/n<sub>A</sub> + S<sub>B</sub>/n<sub>B</sub>, "
                        "not a pooled one), " +
                            std::to_string(c.na) + " vs " + std::to_string(c.nb) + " subjects")
         << ", " << c.test.labellings
         << (c.test.exact ? " labellings (all of them)" : " permutations") << "; "
         << c.fdr.discoveries << " of " << np << " landmarks significant at FDR "
         << fixedNumber(settings.alpha, 2) << " (<a href=\"" << c.file << "\">" << c.file
         << "</a>). "
         << (c.test.exact ? "p = #{t &ge; t<sub>ref</sub>} / L over all L labellings"
                          : "p = (1 + #{t &ge; t<sub>ref</sub>}) / (m + 1)")
         << ": the smallest possible p is " << fixedNumber(floorP, 5)
         << ", so a discovery needs at least " << std::ceil(np * floorP / settings.alpha)
         << " landmarks at that floor.</p>\n";
    html << "<p>Test: " << htmlEscaped(c.testReason) << ".";
    if (!c.leftOut.empty())
    {
      html << " Left out of the paired test (no pair in the other group): ";
      for (std::size_t k = 0; k < c.leftOut.size(); ++k)
      {
        html << (k ? ", " : "") << htmlEscaped(c.leftOut[k]);
      }
      html << ".";
    }
    html << "</p>\n";
  }
  if (result.covariate)
  {
    const CovariateRegression& r = *result.covariate;
    html << "<h2>Shape against " << htmlEscaped(r.name) << "</h2>\n<p>Each landmark's position "
         << "regressed on " << htmlEscaped(r.name) << " over " << r.subjects << " subjects: "
         << "the slope (mm per unit, point array <code>Slope</code>) and the fraction of the "
         << "landmark's variance it explains (<code>RSquared</code>), p by " << r.test.permutations
         << " permutations of " << htmlEscaped(r.name) << " over the subjects, and the false "
         << "discovery rate at " << fixedNumber(settings.alpha, 2) << ": " << r.fdr.discoveries
         << " of " << np << " landmarks significant (<a href=\"" << r.file << "\">" << r.file
         << "</a>).";
    if (!r.leftOut.empty())
    {
      html << " Left out (no number in the column): ";
      for (std::size_t k = 0; k < r.leftOut.size(); ++k)
      {
        html << (k ? ", " : "") << htmlEscaped(r.leftOut[k]);
      }
      html << ".";
    }
    html << "</p>\n";
  }
  for (const std::string& p : pictures)
  {
    html << "<p><img src=\"" << p << "\" alt=\"" << p << "\"></p>\n";
  }
  if (!failedPictures.empty())
  {
    html << "<p><b>Pictures that could not be drawn</b> (the tables and fields above are "
         << "complete):</p><ul>";
    for (const std::string& f : failedPictures)
    {
      html << "<li>" << htmlEscaped(f) << "</li>";
    }
    html << "</ul>\n";
  }
  html << "<h2>Files</h2><ul><li><a href=\"covariance.vtp\">covariance.vtp</a> (landmark "
       << "covariance, its Frobenius norm)</li>";
  for (int j = 1; j <= shapeModes; ++j)
  {
    html << "<li>mode " << j << ": <a href=\"mode-" << j
         << "-minus3sd.vtp\">-3 SD</a>, <a href=\"mode-" << j << "-plus3sd.vtp\">+3 SD</a></li>";
  }
  html << "<li><a href=\"summary.json\">summary.json</a></li></ul></body></html>\n";
  writeFileAtomically(staged.file("index.html"), {html.str()});
  if (settings.keepGoing && !settings.keepGoing())
  {
    throw CancelledError("the analysis was cancelled");
  }
  staged.commit();

  std::ostringstream report;
  report << "Analysis of " << ns << " subjects, " << np << " landmarks"
         << (scaled ? " (shape without size: the model was built with Procrustes scaling)" : "")
         << "\n";
  for (const stats::QualityRow& r : result.quality)
  {
    report << "  " << r.modes << " modes: compactness "
           << fixedNumber(100 * r.compactnessFraction, 1) << " %, reconstruction "
           << fixedNumber(r.reconstruction, 3) << " mm, generalization "
           << fixedNumber(r.generalization, 3) << " mm, specificity "
           << fixedNumber(r.specificity, 3) << " mm\n";
  }
  for (const Comparison& c : result.comparisons)
  {
    report << "  " << c.a << " vs " << c.b << (c.paired ? " (paired)" : "") << ": "
           << c.fdr.discoveries << " of " << np << " landmarks significant at FDR "
           << fixedNumber(settings.alpha, 2) << "\n";
    report << "    test: " << c.testReason << "\n";
    if (!c.leftOut.empty())
    {
      report << "    left out of the paired test (no pair): ";
      for (std::size_t k = 0; k < c.leftOut.size(); ++k)
      {
        report << (k ? ", " : "") << c.leftOut[k];
      }
      report << "\n";
    }
  }
  if (result.comparisons.empty())
  {
    report << "  no groups to compare\n";
  }
  if (result.covariate)
  {
    const CovariateRegression& r = *result.covariate;
    report << "  shape against " << r.name << " (" << r.subjects
           << " subjects): " << r.fdr.discoveries << " of " << np
           << " landmarks significant at FDR " << fixedNumber(settings.alpha, 2) << ", largest R^2 "
           << fixedNumber(r.test.rSquared.maxCoeff(), 3) << "\n";
    if (!r.leftOut.empty())
    {
      report << "    left out (no number in the column): ";
      for (std::size_t k = 0; k < r.leftOut.size(); ++k)
      {
        report << (k ? ", " : "") << r.leftOut[k];
      }
      report << "\n";
    }
  }
  result.report = report.str();
  for (const std::string& f : failedPictures)
  {
    result.warnings.push_back("picture " + f + " (the tables and fields are written)");
  }
  say(1.0, "done");
  return result;
}

} // namespace tubular::ssm
