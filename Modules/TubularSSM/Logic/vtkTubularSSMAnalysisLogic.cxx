#include "vtkTubularSSMAnalysisLogic.h"

#include "Core/Cancel.h"

#include "Core/Errors.h"
#include "Rendering/DisplayCheck.h"
#include "SSMAnalysis.h"
#include "SSMFit.h"
#include "Scene/ParameterValues.h"
#include "Scene/vtkTubularParameterNode.h"
#include "Scene/vtkTubularShapeModelNode.h"

#include <vtkCommand.h>
#include <vtkObjectFactory.h>

vtkStandardNewMacro(vtkTubularSSMAnalysisLogic);

namespace
{

std::string textOf(vtkTubularParameterNode* p, const char* name)
{
  const char* text = p ? p->GetParameter(name) : nullptr;
  return text ? text : "";
}

bool booleanOf(vtkTubularParameterNode* p, const char* name)
{
  const std::string text = textOf(p, name);
  return text.empty() || tubular::parseBoolean(text.c_str());
}

} // namespace

void vtkTubularSSMAnalysisLogic::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "NumberOfComparisons: " << this->NumberOfComparisons << "\n";
}

const char* vtkTubularSSMAnalysisLogic::GetParameterNames()
{
  return "GroupA,GroupB,Test,Permutations,Alpha,Seed,Modes,Samples,ShapeModes,Quality,Pictures,"
         "Threads,Covariate";
}

void vtkTubularSSMAnalysisLogic::SetDefaultParameters(vtkTubularParameterNode* parameters)
{
  if (!parameters)
  {
    return;
  }
  const std::pair<const char*, const char*> defaults[] = {
      {GroupAParameter, ""},       {GroupBParameter, ""},
      {TestParameter, "auto"},     {PermutationsParameter, "10000"},
      {AlphaParameter, "0.05"},    {SeedParameter, "1"},
      {ModesParameter, "0"},       {SamplesParameter, "200"},
      {ShapeModesParameter, "3"},  {QualityParameter, "true"},
      {PicturesParameter, "true"}, {ThreadsParameter, "0"},
      {CovariateParameter, ""}};
  for (const auto& [name, value] : defaults)
  {
    if (!parameters->HasParameter(name))
    {
      parameters->SetParameter(name, value);
    }
  }
}

bool vtkTubularSSMAnalysisLogic::Analyze(const char* modelFolder, const char* subjectTable,
                                         vtkTubularParameterNode* p, const char* outputFolder)
{
  this->ErrorMessage.clear();
  this->Report.clear();
  const tubular::ClearOnExit clearCancel(this->CancelRequested);
  try
  {
    if (!modelFolder || !*modelFolder || !outputFolder || !*outputFolder)
    {
      throw tubular::InvalidInputError(
          "TubularSSMAnalysis needs a model folder and an output folder");
    }
    tubular::ssm::AnalysisSettings s;
    s.subjectTable = subjectTable ? subjectTable : "";
    s.groupA = textOf(p, GroupAParameter);
    s.groupB = textOf(p, GroupBParameter);
    s.test = textOf(p, TestParameter).empty() ? "auto" : textOf(p, TestParameter);
    s.permutations = tubular::parameterInteger(p, PermutationsParameter, 10000, 1, 10000000);
    s.alpha = tubular::parameterNumber(p, AlphaParameter, 0.05, 1e-6, 0.5);
    s.seed =
        static_cast<std::uint64_t>(tubular::parameterInteger(p, SeedParameter, 1, 0, 2147483647));
    s.maxModes = tubular::parameterInteger(p, ModesParameter, 0, 0, 1000);
    s.samples = tubular::parameterInteger(p, SamplesParameter, 200, 1, 1000000);
    s.shapeModes = tubular::parameterInteger(p, ShapeModesParameter, 3, 0, 100);
    s.quality = booleanOf(p, QualityParameter);
    s.pictures = booleanOf(p, PicturesParameter);
    s.threads = tubular::parameterInteger(p, ThreadsParameter, 0, 0, 1024);
    s.covariate = textOf(p, CovariateParameter);
    s.progress = [this](double fraction, const std::string& stage)
    {
      this->ProgressText = stage;
      this->InvokeEvent(vtkCommand::ProgressEvent, &fraction);
    };
    s.keepGoing = [this]() { return !this->CancelRequested.load(); };
    const tubular::ssm::AnalysisResult result =
        tubular::ssm::analyzeModel(modelFolder, s, outputFolder, tubular::currentCommandLine());
    this->NumberOfComparisons = static_cast<int>(result.comparisons.size());
    this->NumberOfDiscoveries =
        result.comparisons.empty() ? 0 : result.comparisons.front().fdr.discoveries;
    this->Report = result.report;
    this->Warnings.clear();
    for (const std::string& w : result.warnings)
    {
      this->Warnings += w + "\n";
    }
    return true;
  }
  catch (const tubular::CancelledError&)
  {
    this->ErrorMessage = "TubularSSMAnalysis: the run was cancelled; nothing was written";
  }
  catch (const tubular::Error& error)
  {
    this->ErrorMessage = error.what();
  }
  catch (const std::bad_alloc&)
  {
    this->ErrorMessage = "TubularSSMAnalysis: not enough memory for this model";
  }
  catch (const std::exception& error)
  {
    this->ErrorMessage = std::string("TubularSSMAnalysis: ") + error.what();
  }
  return false;
}

bool vtkTubularSSMAnalysisLogic::FitSubject(const char* modelFolder, const char* subject,
                                            const char* side, const char* outputFolder, int threads)
{
  this->ErrorMessage.clear();
  this->Report.clear();
  const tubular::ClearOnExit clearCancel(this->CancelRequested);
  try
  {
    if (!modelFolder || !*modelFolder || !subject || !*subject || !outputFolder || !*outputFolder)
    {
      throw tubular::InvalidInputError("fitting a subject needs a model folder, the subject's "
                                       "file and an output folder");
    }
    const std::string s = side ? side : "";
    if (s != "L" && s != "R" && !s.empty() && s != "both")
    {
      throw tubular::InvalidInputError("side '" + s + "' is neither L, R nor both");
    }
    tubular::ssm::FitSettings settings;
    settings.side = s == "L" || s == "R" ? s[0] : '?';
    settings.threads = threads;
    settings.progress = [this](double fraction, const std::string& stage)
    {
      this->ProgressText = stage;
      this->InvokeEvent(vtkCommand::ProgressEvent, &fraction);
    };
    settings.keepGoing = [this]() { return !this->CancelRequested.load(); };
    const tubular::ssm::FitResult r =
        tubular::ssm::fitSubject(modelFolder, subject, settings, outputFolder);
    this->Mahalanobis = r.mahalanobis;
    this->ResidualMean = r.residualMean;
    this->FittedSide = std::string(1, r.side);
    this->Report = r.report;
    this->Warnings.clear();
    for (const std::string& w : r.warnings)
    {
      this->Warnings += w + "\n";
    }
    return true;
  }
  catch (const tubular::CancelledError&)
  {
    this->ErrorMessage = "the fit was cancelled; nothing was written";
  }
  catch (const tubular::Error& error)
  {
    this->ErrorMessage = error.what();
  }
  catch (const std::exception& error)
  {
    this->ErrorMessage = std::string("fitting the subject: ") + error.what();
  }
  return false;
}

bool vtkTubularSSMAnalysisLogic::AnalyzeNode(vtkTubularShapeModelNode* model,
                                             const char* subjectTable,
                                             vtkTubularParameterNode* parameters,
                                             const char* outputFolder)
{
  const char* folder = model ? model->GetAttribute("TubularSSM.OutputFolder") : nullptr;
  if (!folder || !*folder)
  {
    this->ErrorMessage =
        std::string("the ShapeModel node") +
        (model && model->GetName() ? " '" + std::string(model->GetName()) + "'" : std::string()) +
        " has no TubularSSM.OutputFolder: build it with TubularSSM first";
    return false;
  }
  return this->Analyze(folder, subjectTable, parameters, outputFolder);
}
