#include "vtkTubularSSMLogic.h"

#include "Core/Cancel.h"

#include "Core/Errors.h"
#include "Core/Parallel.h"
#include "IO/OutputFolder.h"
#include "SSMModel.h"
#include "SSMPreparation.h"
#include "SSMSubjects.h"
#include "Scene/ParameterValues.h"
#include "Scene/vtkTubularParameterNode.h"
#include "Scene/vtkTubularShapeModelNode.h"

#include <vtkCommand.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <sstream>

namespace fs = std::filesystem;
using tubular::parseBoolean;

vtkStandardNewMacro(vtkTubularSSMLogic);

namespace
{

struct Settings
{
  tubular::ssm::PreparationSettings preparation;
  tubular::ssm::ModelSettings model;
  nlohmann::json json;
};

std::string choiceOf(vtkTubularParameterNode* p, const char* name, const char* fallback,
                     std::initializer_list<const char*> choices)
{
  const char* text = p ? p->GetParameter(name) : nullptr;
  const std::string value = text && *text ? text : fallback;
  for (const char* c : choices)
  {
    if (value == c)
    {
      return value;
    }
  }
  std::string list;
  for (const char* c : choices)
  {
    list += (list.empty() ? "" : ", ") + std::string(c);
  }
  throw tubular::InvalidInputError(std::string("the setting ") + name + " = '" + value +
                                   "' is not one of " + list);
}

Settings settingsFrom(vtkTubularParameterNode* p)
{
  using L = vtkTubularSSMLogic;
  Settings s;
  auto& prep = s.preparation;
  prep.method = choiceOf(p, L::MethodParameter, "stretch", {"stretch", "conformal"});
  prep.label = tubular::parameterInteger(p, L::LabelParameter, 0, 0, 65535);
  prep.inputKind = choiceOf(p, L::InputKindParameter, "auto", {"auto", "labelmap", "ct"});
  prep.threshold = tubular::parameterNumber(p, L::ThresholdParameter, 700.0, -3000.0, 30000.0);
  prep.openingRadius = tubular::parameterNumber(p, L::OpeningRadiusParameter, 0.0, 0.0, 1000.0);
  prep.repairResolution =
      tubular::parameterNumber(p, L::RepairResolutionParameter, 0.0, 0.0, 100.0);
  auto& c = s.model.correspondence;
  c.levels = tubular::parameterInteger(p, L::LevelsParameter, 3, 0, 5);
  c.landmarks = tubular::parameterInteger(p, L::LandmarksParameter, 250, 16, 100000);
  c.deformationWeight = tubular::parameterNumber(p, L::RegularizationParameter, 0.2, 0.0, 1e6);
  c.cutoff = tubular::parameterNumber(p, L::CutoffParameter, 0.01, 1e-12, 1e6);
  c.threads = tubular::parameterInteger(p, L::ThreadsParameter, 0, 0, 1024);
  c.uniformSampling = !p || !p->GetParameter(L::UniformSamplingParameter) ||
                      parseBoolean(p->GetParameter(L::UniformSamplingParameter));
  c.maxIterations = tubular::parameterInteger(p, L::MaxIterationsParameter, 1000, 1, 100000);
  s.model.controlPoints = tubular::parameterInteger(p, L::ControlPointsParameter, 16, 4, 256);
  s.model.fitSamples = tubular::parameterInteger(p, L::FitSamplesParameter, 10000, 100, 10000000);
  s.model.scaling = p && p->GetParameter(L::ScalingParameter) &&
                    parseBoolean(p->GetParameter(L::ScalingParameter));
  if (c.landmarks * std::pow(4.0, std::max(0, c.levels - 1)) > 2e6)
  {
    throw tubular::InvalidInputError("Landmarks x 4^(Levels - 1) is more than 2 million landmarks");
  }
  s.json = {{"method", prep.method},
            {"label", prep.label},
            {"inputKind", prep.inputKind},
            {"threshold", prep.threshold},
            {"openingRadius", prep.openingRadius},
            {"repairResolution", prep.repairResolution},
            {"levels", c.levels},
            {"landmarks", c.landmarks},
            {"regularization", c.deformationWeight},
            {"cutoff", c.cutoff},
            {"uniformSampling", c.uniformSampling},
            {"uniformityWeight", c.uniformityWeight},
            {"maxIterations", c.maxIterations},
            {"controlPoints", s.model.controlPoints},
            {"fitSamples", s.model.fitSamples},
            {"scaling", s.model.scaling}};
  return s;
}

std::string cacheFolderOf(const std::string& outputFolder)
{
  return (fs::path(outputFolder) / tubular::ssm::kCacheFolder).string();
}

std::string text(const char* s)
{
  return s ? s : "";
}

// The output folder, when it lies inside the input folder, is not a subject.
std::string skipFolderFor(const std::string& inputFolder, const std::string& outputFolder)
{
  std::error_code error;
  if (outputFolder.empty() || !fs::exists(outputFolder, error))
  {
    return "";
  }
  const fs::path parent = fs::canonical(outputFolder, error).parent_path();
  return !error && fs::equivalent(parent, inputFolder, error) ? outputFolder : "";
}

} // namespace

void vtkTubularSSMLogic::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "ModelledSubjects: " << this->NumberOfModelledSubjects << "\n";
}

const char* vtkTubularSSMLogic::GetParameterNames()
{
  static const std::string names = []
  {
    std::string joined;
    for (const char* name :
         {LevelsParameter, LandmarksParameter, RegularizationParameter, CutoffParameter,
          MethodParameter, ThreadsParameter, UniformSamplingParameter, LabelParameter,
          InputKindParameter, ThresholdParameter, OpeningRadiusParameter, RepairResolutionParameter,
          ControlPointsParameter, FitSamplesParameter, MaxIterationsParameter, ScalingParameter})
    {
      joined += (joined.empty() ? "" : ",") + std::string(name);
    }
    return joined;
  }();
  return names.c_str();
}

void vtkTubularSSMLogic::SetDefaultParameters(vtkTubularParameterNode* parameters)
{
  if (!parameters)
  {
    return;
  }
  parameters->SetModuleName("TubularSSM");
  const std::pair<const char*, const char*> defaults[] = {{LevelsParameter, "3"},
                                                          {LandmarksParameter, "250"},
                                                          {RegularizationParameter, "0.2"},
                                                          {CutoffParameter, "0.01"},
                                                          {MethodParameter, "stretch"},
                                                          {ThreadsParameter, "0"},
                                                          {UniformSamplingParameter, "true"},
                                                          {LabelParameter, "0"},
                                                          {InputKindParameter, "auto"},
                                                          {ThresholdParameter, "700"},
                                                          {OpeningRadiusParameter, "0"},
                                                          {RepairResolutionParameter, "0"},
                                                          {ControlPointsParameter, "16"},
                                                          {FitSamplesParameter, "10000"},
                                                          {MaxIterationsParameter, "1000"},
                                                          {ScalingParameter, "false"}};
  for (const auto& [name, value] : defaults)
  {
    if (!parameters->HasParameter(name))
    {
      parameters->SetParameter(name, value);
    }
  }
}

void vtkTubularSSMLogic::SetProgress(double fraction, const std::string& stage)
{
  std::lock_guard<std::mutex> lock(this->ProgressMutex);
  this->Progress = fraction;
  this->ProgressText = stage;
  this->InvokeEvent(vtkCommand::ProgressEvent, &fraction);
}

bool vtkTubularSSMLogic::Fail(const std::string& message)
{
  this->ErrorMessage = message;
  return false;
}

bool vtkTubularSSMLogic::PrepareOutputFolder(const char* outputFolder, const char* inputFolder)
{
  this->ErrorMessage.clear();
  try
  {
    tubular::ssm::claimOutputFolder(text(outputFolder), {text(inputFolder)});
    return true;
  }
  catch (const tubular::Error& error)
  {
    return this->Fail(error.what());
  }
}

const char* vtkTubularSSMLogic::ListSubjects(const char* inputFolder, const char* subjectTable,
                                             const char* outputFolder)
{
  this->ErrorMessage.clear();
  this->SubjectList.clear();
  try
  {
    const auto list =
        tubular::ssm::discoverSubjects(text(inputFolder), text(subjectTable),
                                       skipFolderFor(text(inputFolder), text(outputFolder)));
    for (const auto& s : list.subjects)
    {
      this->SubjectList += s.id + "\t" + s.path + "\n";
    }
  }
  catch (const tubular::Error& error)
  {
    this->Fail(error.what());
  }
  return this->SubjectList.c_str();
}

bool vtkTubularSSMLogic::PrepareSubject(const char* inputFolder, const char* subjectTable,
                                        const char* id, vtkTubularParameterNode* parameters,
                                        const char* outputFolder)
{
  this->ErrorMessage.clear();
  try
  {
    const Settings settings = settingsFrom(parameters);
    tubular::ssm::claimOutputFolder(text(outputFolder), {text(inputFolder), text(subjectTable)});
    const auto list =
        tubular::ssm::discoverSubjects(text(inputFolder), text(subjectTable),
                                       skipFolderFor(text(inputFolder), text(outputFolder)));
    const auto it =
        std::find_if(list.subjects.begin(), list.subjects.end(),
                     [&](const tubular::ssm::SubjectRecord& s) { return s.id == text(id); });
    if (it == list.subjects.end())
    {
      return this->Fail("input folder '" + text(inputFolder) + "' has no subject '" + text(id) +
                        "'");
    }
    const auto prepared =
        tubular::ssm::prepareSubject(*it, settings.preparation, cacheFolderOf(text(outputFolder)));
    this->NumberOfCachedSubjects = prepared.fromCache ? 1 : 0;
    if (!prepared.ok)
    {
      return this->Fail(prepared.problem);
    }
    return true;
  }
  catch (const tubular::Error& error)
  {
    return this->Fail(error.what());
  }
}

bool vtkTubularSSMLogic::BuildModel(const char* inputFolder, const char* subjectTable,
                                    vtkTubularParameterNode* parameters, const char* outputFolder,
                                    vtkTubularShapeModelNode* model)
{
  this->ErrorMessage.clear();
  this->Report.clear();
  this->Skipped.clear();
  this->Warnings.clear();
  this->SummaryLine.clear();
  this->NumberOfRepairedSubjects = 0;
  this->Converged = true;
  this->MeanLengthMm = 0.0;
  this->NumberOfModelledSubjects = this->NumberOfSkippedSubjects = this->NumberOfCachedSubjects = 0;
  const tubular::ClearOnExit clearCancel(this->CancelRequested);
  const std::string input = text(inputFolder), output = text(outputFolder);
  const std::string distributedText = this->DistributedPreparation;
  this->DistributedPreparation.clear();
  try
  {
    Settings settings = settingsFrom(parameters);
    // One run at a time in a model folder (a second one refuses, naming the first). What killed
    // runs left beside the output goes first: it could look like subjects when the output lies
    // in the input folder.
    const tubular::FolderLock lock(output, "TubularSSM");
    tubular::removeDeadRunsDebris(output);
    std::error_code code;
    const bool existed = std::filesystem::exists(output, code);
    // The subjects are found and counted before anything is written: a folder that cannot make
    // a model leaves no output behind.
    const auto list =
        tubular::ssm::discoverSubjects(input, text(subjectTable), skipFolderFor(input, output));
    if (list.subjects.size() < 3)
    {
      std::string named;
      for (const auto& subject : list.subjects)
      {
        named += (named.empty() ? "" : ", ") + subject.id;
      }
      return this->Fail(list.subjects.empty()
                            ? "input folder '" + input +
                                  "' holds no segmentation (images .nrrd .nii .nii.gz .mha .mhd, "
                                  "DICOM folders, or surfaces .vtk .vtp .stl .ply .obj)"
                            : "input folder '" + input + "' holds " +
                                  std::to_string(list.subjects.size()) + " subject" +
                                  (list.subjects.size() == 1 ? "" : "s") + " (" + named +
                                  "); a shape model needs at least 3 usable subjects");
    }
    tubular::ssm::claimOutputFolder(output, {input, text(subjectTable)});
    // A folder this run made that holds nothing worth keeping (no subject could be prepared) is
    // removed again when the run fails.
    const auto discardNewFolder = [&]
    {
      if (!existed)
      {
        std::filesystem::remove_all(output, code);
      }
    };
    std::vector<std::string> warnings;
    for (const std::string& file : list.notInTable)
    {
      warnings.push_back("file '" + file + "' of the input folder is not in the subject table '" +
                         list.tablePath + "': left out (add a row for it to model it)");
    }
    for (const std::string& file : list.unreadable)
    {
      warnings.push_back("'" + file +
                         "' in the input folder is not a regular file (a FIFO, a device or a "
                         "dangling link): left out unread");
    }
    for (const std::string& warning : warnings)
    {
      this->Warnings += warning + "\n";
    }
    // The per-subject stage, in parallel, each result cached as it is made.
    const int n = static_cast<int>(list.subjects.size());
    std::vector<tubular::ssm::PreparedSubject> prepared(n);
    std::atomic<int> done{0};
    const auto start = std::chrono::steady_clock::now();
    this->SetProgress(0.0, "preparing subjects: " + std::to_string(n) + " in " + input);
    tubular::parallelFor(n, settings.model.correspondence.threads,
                         [&](int i)
                         {
                           if (this->CancelRequested)
                           {
                             prepared[i].id = list.subjects[i].id;
                             prepared[i].problem = "cancelled";
                             return;
                           }
                           prepared[i] = tubular::ssm::prepareSubject(
                               list.subjects[i], settings.preparation, cacheFolderOf(output));
                           const int finished = ++done;
                           this->SetProgress(0.5 * finished / n,
                                             "preparing subjects: " + list.subjects[i].id +
                                                 " done (" + std::to_string(finished) + " of " +
                                                 std::to_string(n) + ")");
                         });
    if (this->CancelRequested)
    {
      return this->Fail(
          "TubularSSM: the run was cancelled (the subjects prepared so far are cached)");
    }
    const double preparationSeconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::vector<tubular::ssm::PreparedSubject> usable;
    std::vector<std::pair<std::string, std::string>> skipped;
    std::ostringstream report;
    for (auto& p : prepared)
    {
      this->NumberOfCachedSubjects += p.fromCache ? 1 : 0;
      if (p.ok)
      {
        usable.push_back(std::move(p));
      }
      else
      {
        skipped.emplace_back(p.id, p.problem);
        this->Skipped += p.id + ": " + p.problem + "\n";
      }
    }
    for (const auto& id : list.missing)
    {
      skipped.emplace_back(
          id, "listed in the subject table but no file of the input folder is this subject");
      this->Skipped += id + ": listed in the subject table, no such file\n";
    }
    this->NumberOfSkippedSubjects = static_cast<int>(skipped.size());
    // A preparation on a cluster's workers: this run only read their cache, so their times and
    // cache hits are the ones to report.
    nlohmann::json distributed;
    if (!distributedText.empty())
    {
      distributed = nlohmann::json::parse(distributedText, nullptr, false);
      if (!distributed.is_object())
      {
        distributed = nlohmann::json();
      }
    }
    double reportedSeconds = preparationSeconds;
    if (distributed.is_object())
    {
      int cachedBefore = 0;
      if (distributed.contains("subjects") && distributed["subjects"].is_object())
      {
        for (const auto& [id, s] : distributed["subjects"].items())
        {
          cachedBefore += s.is_object() && s.value("cached", false) ? 1 : 0;
        }
      }
      this->NumberOfCachedSubjects = cachedBefore;
      reportedSeconds = distributed.value("wallSeconds", preparationSeconds);
      report << "Prepared " << usable.size() << " of " << n << " subjects on "
             << distributed.value("workers", 0) << " workers in " << std::fixed
             << std::setprecision(1) << reportedSeconds << " s (" << cachedBefore
             << " from the cache)\n";
    }
    else
    {
      report << "Prepared " << usable.size() << " of " << n << " subjects in " << std::fixed
             << std::setprecision(1) << preparationSeconds << " s (" << this->NumberOfCachedSubjects
             << " from the cache)\n";
    }
    if (!this->Skipped.empty())
    {
      report << "Skipped:\n" << this->Skipped;
    }
    if (usable.size() < 3)
    {
      this->Report = report.str();
      if (usable.empty() && !this->CancelRequested)
      {
        discardNewFolder();
      }
      return this->Fail("TubularSSM: a shape model needs at least 3 usable subjects, and only " +
                        std::to_string(usable.size()) + " of the " + std::to_string(n) + " in '" +
                        input + "' could be prepared" +
                        (this->Skipped.empty() ? "" : ":\n" + this->Skipped));
    }
    settings.model.correspondence.progress = [this](double f, const std::string& stage)
    { this->SetProgress(0.5 + 0.5 * f, stage); };
    settings.model.correspondence.keepGoing = [this]() { return !this->CancelRequested.load(); };
    nlohmann::json run = {{"settings", settings.json},
                          {"inputFolder", input},
                          {"subjectTable", list.tablePath},
                          {"ignoredFiles", list.ignored},
                          {"notInTable", list.notInTable},
                          {"unreadableEntries", list.unreadable},
                          {"warnings", warnings},
                          {"preparationSeconds", reportedSeconds},
                          {"preparedFromCache", this->NumberOfCachedSubjects}};
    if (distributed.is_object())
    {
      run["distributedPreparation"] = distributed;
      run["cacheReadSeconds"] = preparationSeconds;
    }
    const tubular::ssm::ModelResult result =
        tubular::ssm::buildModel(list.subjects, usable, skipped, settings.model, output, run);
    this->NumberOfModelledSubjects = result.modelled;
    this->Warnings.clear(); // the model's warnings begin with those above
    for (const std::string& warning : result.warnings)
    {
      this->Warnings += warning + "\n";
    }
    this->DescriptionLength = result.descriptionLength;
    this->MeanLength = result.meanLength;
    this->MeanLengthMm = result.meanLengthMm;
    this->NumberOfRepairedSubjects = result.repaired;
    this->Converged = result.converged;
    this->SummaryLine = result.summaryLine;
    report << result.report;
    this->Report = report.str();
    if (model)
    {
      model->SetAndObservePolyData(result.model);
      model->SetAttribute("TubularSSM.OutputFolder", output.c_str());
      model->SetAttribute("TubularSSM.Subjects", std::to_string(result.modelled).c_str());
      if (!model->GetName() || !*model->GetName())
      {
        model->SetName("ShapeModel");
      }
    }
    this->SetProgress(1.0, "done");
    return true;
  }
  catch (const tubular::Error& error)
  {
    return this->Fail(this->CancelRequested ? std::string("TubularSSM: the run was cancelled")
                                            : error.what());
  }
  catch (const std::bad_alloc&)
  {
    return this->Fail("TubularSSM: not enough memory for this population");
  }
}
