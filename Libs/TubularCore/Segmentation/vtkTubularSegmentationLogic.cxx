#include "Segmentation/vtkTubularSegmentationLogic.h"

#include "Core/Cancel.h"
#include "Core/Errors.h"
#include "Scene/ParameterValues.h"
#include "Scene/vtkTubularLabelMapNode.h"
#include "Scene/vtkTubularModelNode.h"
#include "Scene/vtkTubularParameterNode.h"
#include "Scene/vtkTubularScene.h"
#include "Scene/vtkTubularTableNode.h"
#include "Scene/vtkTubularVolumeNode.h"
#include "Segmentation/SegmentationPipeline.h"

#include <vtkCommand.h>
#include <vtkDoubleArray.h>
#include <vtkImageData.h>
#include <vtkIntArray.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>
#include <vtkTable.h>

#include <cmath>
#include <iomanip>
#include <sstream>

vtkStandardNewMacro(vtkTubularSegmentationLogic);

namespace
{

using Logic = vtkTubularSegmentationLogic;
using tubular::SegmentationSettings;

std::string number(double value)
{
  std::ostringstream out;
  out.precision(10);
  out << value;
  return out.str();
}

SegmentationSettings presetSettings(const std::string& preset)
{
  if (preset == "colon")
  {
    return tubular::colonLumenSettings();
  }
  if (preset == "bone")
  {
    return tubular::boneSettings();
  }
  if (preset == "labels")
  {
    return tubular::labelMapSettings({});
  }
  throw tubular::InvalidInputError("unknown preset '" + preset + "' (colon, bone or labels)");
}

// The names of the enumerated settings on the parameter node, both ways.
template <typename Value>
using NameTable = std::vector<std::pair<std::string, Value>>;

const NameTable<SegmentationSettings::Component> kComponents = {
    {"all", SegmentationSettings::Component::All},
    {"largest", SegmentationSettings::Component::Largest},
    {"inside", SegmentationSettings::Component::LargestInside},
    {"seed", SegmentationSettings::Component::Seed}};
const NameTable<SegmentationSettings::Opening> kOpenings = {
    {"none", SegmentationSettings::Opening::None},
    {"ends", SegmentationSettings::Opening::FarthestEnds},
    {"axis", SegmentationSettings::Opening::PrincipalAxis},
    {"points", SegmentationSettings::Opening::Points}};
const NameTable<tubular::ManifoldRepair> kRepairs = {{"fill", tubular::ManifoldRepair::Fill},
                                                     {"carve", tubular::ManifoldRepair::Carve}};

template <typename Value>
std::string nameOf(const NameTable<Value>& table, Value value)
{
  for (const auto& [name, v] : table)
  {
    if (v == value)
    {
      return name;
    }
  }
  return table.front().first;
}

template <typename Value>
Value valueOf(const NameTable<Value>& table, const std::string& name, const char* parameter)
{
  std::string choices;
  for (const auto& [n, v] : table)
  {
    if (n == name)
    {
      return v;
    }
    choices += (choices.empty() ? "" : ", ") + n;
  }
  throw tubular::InvalidInputError(std::string("parameter ") + parameter + " expects one of " +
                                   choices + ", got '" + name + "'");
}

// One value: "" means unbounded.
double bound(const char* text, const char* what, double unbounded)
{
  if (!text || !*text)
  {
    return unbounded;
  }
  return tubular::parseNumbers(text, what, 1)[0];
}

SegmentationSettings settingsFrom(vtkTubularParameterNode* parameters, bool labelMap)
{
  const auto get = [parameters](const char* name) -> const char*
  {
    const char* value = parameters ? parameters->GetParameter(name) : nullptr;
    return value && *value ? value : nullptr;
  };
  const auto has = [&](const char* name) { return get(name) != nullptr; };
  const std::string preset =
      get(Logic::PresetParameter) ? get(Logic::PresetParameter) : (labelMap ? "labels" : "colon");
  SegmentationSettings s = presetSettings(preset);

  if (parameters && parameters->HasParameter(Logic::LowerThresholdParameter))
  {
    s.lower = bound(parameters->GetParameter(Logic::LowerThresholdParameter), "LowerThreshold",
                    -HUGE_VAL);
  }
  if (parameters && parameters->HasParameter(Logic::UpperThresholdParameter))
  {
    s.upper =
        bound(parameters->GetParameter(Logic::UpperThresholdParameter), "UpperThreshold", HUGE_VAL);
  }
  for (const double label : tubular::parseNumbers(get(Logic::LabelsParameter), "Labels"))
  {
    if (label != std::round(label))
    {
      throw tubular::InvalidInputError("parameter Labels expects whole numbers, got " +
                                       number(label));
    }
    s.labels.push_back(static_cast<int>(label));
  }
  if (preset == "labels" && s.labels.empty())
  {
    throw tubular::InvalidInputError("the labels preset needs the label values to segment "
                                     "(parameter Labels, e.g. 20)");
  }
  const auto box = tubular::parseNumbers(get(Logic::ClipBoxParameter), "ClipBox", 6);
  if (!box.empty())
  {
    s.clipBox = std::array<double, 6>{box[0], box[1], box[2], box[3], box[4], box[5]};
  }
  const auto whole = [&](const char* name, double low, double high) -> std::optional<long long>
  {
    const auto values = tubular::parseNumbers(get(name), name, 1);
    if (values.empty())
    {
      return std::nullopt;
    }
    if (values[0] != std::round(values[0]) || values[0] < low || values[0] > high)
    {
      throw tubular::InvalidInputError(std::string("parameter ") + name +
                                       " expects a whole number from " + number(low) + " to " +
                                       number(high) + ", got " + number(values[0]));
    }
    return static_cast<long long>(values[0]);
  };
  if (const auto minimum = whole(Logic::MinimumComponentSizeParameter, 0, 1e12))
  {
    s.minimumComponentVoxels = static_cast<size_t>(*minimum);
  }
  if (const auto closing = whole(Logic::ClosingIterationsParameter, 0, 50))
  {
    s.closingIterations = static_cast<int>(*closing);
  }
  const auto seed = tubular::parseNumbers(get(Logic::SeedPointParameter), "SeedPoint", 3);
  if (!seed.empty())
  {
    s.seedPoint = tubular::RasPoint{seed[0], seed[1], seed[2]};
    s.component = SegmentationSettings::Component::Seed; // a seed says which component
  }
  if (has(Logic::ComponentParameter))
  {
    s.component = valueOf(kComponents, get(Logic::ComponentParameter), "Component");
  }
  if (has(Logic::FillCavitiesParameter))
  {
    s.fillCavities = tubular::parseBoolean(get(Logic::FillCavitiesParameter));
  }
  if (has(Logic::ManifoldRepairParameter))
  {
    s.repair = valueOf(kRepairs, get(Logic::ManifoldRepairParameter), "ManifoldRepair");
  }
  const auto smoothing = tubular::parseNumbers(get(Logic::SmoothingParameter), "Smoothing", 1);
  if (!smoothing.empty())
  {
    s.smoothing = smoothing[0];
  }
  if (const auto target = whole(Logic::TargetTrianglesParameter, 0, 1e12))
  {
    s.targetTriangles = *target;
  }
  const auto points = tubular::parseNumbers(get(Logic::OpeningPointsParameter), "OpeningPoints", 6);
  if (!points.empty())
  {
    s.openingPoints =
        std::array<tubular::RasPoint, 2>{tubular::RasPoint{points[0], points[1], points[2]},
                                         tubular::RasPoint{points[3], points[4], points[5]}};
    s.opening = SegmentationSettings::Opening::Points;
  }
  if (has(Logic::OpeningParameter))
  {
    s.opening = valueOf(kOpenings, get(Logic::OpeningParameter), "Opening");
  }
  const auto radius = tubular::parseNumbers(get(Logic::OpeningRadiusParameter), "OpeningRadius", 1);
  if (!radius.empty())
  {
    s.openingRadius = radius[0];
  }
  if (has(Logic::TaggedFluidParameter))
  {
    const std::string fluid = get(Logic::TaggedFluidParameter);
    if (fluid == "none")
    {
      s.taggedFluidLower.reset();
    }
    else
    {
      s.taggedFluidLower = tubular::parseNumbers(fluid.c_str(), "TaggedFluid", 1)[0];
    }
  }
  const auto segments =
      tubular::parseNumbers(get(Logic::SegmentMinimumVolumeParameter), "SegmentMinimumVolume", 1);
  if (!segments.empty())
  {
    if (!(segments[0] >= 0.0 && segments[0] <= 1e6))
    {
      throw tubular::InvalidInputError(
          "parameter SegmentMinimumVolume expects mL from 0 (the largest segment only), got " +
          number(segments[0]));
    }
    s.segmentMinimumVolume = 1000.0 * segments[0];
  }
  if (has(Logic::RepairHandlesParameter))
  {
    s.repairHandles = tubular::parseBoolean(get(Logic::RepairHandlesParameter));
  }
  return s;
}

std::string nodeName(vtkTubularVolumeNode* node)
{
  return node && node->GetName() && *node->GetName() ? node->GetName() : "(unnamed)";
}

} // namespace

const char* vtkTubularSegmentationLogic::GetParameterNames()
{
  static const std::string names = []
  {
    std::string joined;
    for (const char* name :
         {PresetParameter, LowerThresholdParameter, UpperThresholdParameter, LabelsParameter,
          ClipBoxParameter, MinimumComponentSizeParameter, ClosingIterationsParameter,
          ComponentParameter, SeedPointParameter, FillCavitiesParameter, ManifoldRepairParameter,
          SmoothingParameter, TargetTrianglesParameter, OpeningParameter, OpeningPointsParameter,
          OpeningRadiusParameter, TaggedFluidParameter, SegmentMinimumVolumeParameter,
          RepairHandlesParameter})
    {
      joined += (joined.empty() ? "" : ",") + std::string(name);
    }
    return joined;
  }();
  return names.c_str();
}

void vtkTubularSegmentationLogic::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Progress: " << this->Progress << " (" << this->ProgressText << ")\n";
}

void vtkTubularSegmentationLogic::SetProgress(double fraction, const std::string& text)
{
  this->Progress = fraction;
  this->ProgressText = text;
  this->InvokeEvent(vtkCommand::ProgressEvent, &fraction);
  if (this->CancelRequested.exchange(false))
  {
    throw tubular::CancelledError("the run was cancelled");
  }
}

void vtkTubularSegmentationLogic::SetDefaultParameters(vtkTubularParameterNode* parameters,
                                                       const char* preset)
{
  if (!parameters)
  {
    return;
  }
  this->ErrorMessage.clear();
  SegmentationSettings s;
  try
  {
    s = presetSettings(preset ? preset : "colon");
  }
  catch (const tubular::Error& error)
  {
    this->ErrorMessage = error.what();
    return;
  }
  const auto set = [parameters](const char* name, const std::string& value)
  {
    if (!parameters->HasParameter(name))
    {
      parameters->SetParameter(name, value.c_str());
    }
  };
  set(PresetParameter, preset ? preset : "colon");
  set(LowerThresholdParameter, std::isinf(s.lower) ? "" : number(s.lower));
  set(UpperThresholdParameter, std::isinf(s.upper) ? "" : number(s.upper));
  set(LabelsParameter, "");
  set(ClipBoxParameter, "");
  set(MinimumComponentSizeParameter, std::to_string(s.minimumComponentVoxels));
  set(ClosingIterationsParameter, std::to_string(s.closingIterations));
  set(ComponentParameter, nameOf(kComponents, s.component));
  set(SeedPointParameter, "");
  set(FillCavitiesParameter, s.fillCavities ? "true" : "false");
  set(ManifoldRepairParameter, nameOf(kRepairs, s.repair));
  set(SmoothingParameter, number(s.smoothing));
  set(TargetTrianglesParameter, std::to_string(s.targetTriangles));
  set(OpeningParameter, nameOf(kOpenings, s.opening));
  set(OpeningPointsParameter, "");
  set(OpeningRadiusParameter, number(s.openingRadius));
  set(TaggedFluidParameter, s.taggedFluidLower ? number(*s.taggedFluidLower) : "none");
  set(SegmentMinimumVolumeParameter, number(s.segmentMinimumVolume / 1000.0));
  set(RepairHandlesParameter, s.repairHandles ? "true" : "false");
}

bool vtkTubularSegmentationLogic::Segment(vtkTubularVolumeNode* input,
                                          vtkTubularParameterNode* parameters,
                                          vtkTubularModelNode* output)
{
  const tubular::ClearOnExit clearCancel(this->CancelRequested);
  this->ErrorMessage.clear();
  const std::string name = nodeName(input);
  if (!input || !input->GetImageData())
  {
    this->ErrorMessage = "Segmentation: volume '" + name + "' holds no image";
    return false;
  }
  if (!output)
  {
    this->ErrorMessage = "Segmentation: no output model given";
    return false;
  }
  try
  {
    const SegmentationSettings settings =
        settingsFrom(parameters, input->IsA("vtkTubularLabelMapNode") != 0);
    vtkNew<vtkMatrix4x4> ijkToRas;
    input->GetIJKToRASMatrix(ijkToRas);
    const tubular::SegmentationResult result = tubular::segmentImage(
        input->GetImageData(), ijkToRas, settings,
        [this](double fraction, const std::string& stage) { this->SetProgress(fraction, stage); });
    output->SetAndObservePolyData(result.surface);
    if (input->GetID() && output->GetScene() && output->GetScene() == input->GetScene())
    {
      output->SetNodeReferenceID("source", input->GetID());
    }
    this->Report = result.report();
    this->NumberOfTriangles = result.surface->GetNumberOfPolys();
    this->NumberOfVoxels = static_cast<long long>(result.voxels);
    this->NumberOfBoundaries = static_cast<int>(result.topology.boundaryLoopSizes.size());
    this->NumberOfSegments = static_cast<int>(result.segments.size());
    this->SegmentGaps.clear();
    for (size_t i = 0; i + 1 < result.segments.size(); ++i)
    {
      this->SegmentGaps +=
          (i ? "," : "") + number(std::round(result.segments[i].gapToNext * 10.0) / 10.0);
    }
    this->NumberOfComponents = result.topology.componentCount;
    this->NumberOfHandles = static_cast<int>(result.handles.size());
    this->Genus = result.topology.genus;
    return true;
  }
  catch (const tubular::CancelledError&)
  {
    this->ErrorMessage = "Segmentation: the run was cancelled; nothing was changed";
  }
  catch (const tubular::Error& error)
  {
    this->ErrorMessage = "Segmentation: volume '" + name + "': " + error.what();
  }
  catch (const std::exception& error)
  {
    this->ErrorMessage = "Segmentation: volume '" + name + "': unexpected failure: " + error.what();
  }
  return false;
}

bool vtkTubularSegmentationLogic::CompareThresholds(vtkTubularVolumeNode* input,
                                                    vtkTubularParameterNode* parameters,
                                                    const char* lowers, vtkTubularScene* scene,
                                                    vtkTubularTableNode* table)
{
  const tubular::ClearOnExit clearCancel(this->CancelRequested);
  this->ErrorMessage.clear();
  const std::string name = nodeName(input);
  if (!input || !input->GetImageData() || !scene || !table)
  {
    this->ErrorMessage = "Segmentation: comparing thresholds needs a volume with an image, a "
                         "scene and a table node";
    return false;
  }
  try
  {
    const std::vector<double> thresholds = tubular::parseNumbers(lowers, "candidate thresholds");
    if (thresholds.empty())
    {
      throw tubular::InvalidInputError("no candidate threshold given");
    }
    const SegmentationSettings settings =
        settingsFrom(parameters, input->IsA("vtkTubularLabelMapNode") != 0);
    vtkNew<vtkMatrix4x4> ijkToRas;
    input->GetIJKToRASMatrix(ijkToRas);
    const auto candidates = tubular::compareThresholds(
        input->GetImageData(), ijkToRas, settings, thresholds,
        [this](double fraction, const std::string& stage) { this->SetProgress(fraction, stage); });

    vtkNew<vtkTable> rows;
    vtkNew<vtkDoubleArray> threshold;
    threshold->SetName("threshold");
    vtkNew<vtkDoubleArray> selected, kept, triangles;
    selected->SetName("selected voxels");
    kept->SetName("surface voxels");
    triangles->SetName("triangles");
    vtkNew<vtkIntArray> components, genus, boundaries, valid;
    components->SetName("components");
    genus->SetName("genus");
    boundaries->SetName("boundaries");
    valid->SetName("valid tube");
    vtkNew<vtkStringArray> model, problem;
    model->SetName("model");
    problem->SetName("problem");
    std::ostringstream report;
    report << std::left << std::setw(10) << "threshold" << std::setw(14) << "voxels"
           << std::setw(12) << "components" << std::setw(11) << "triangles" << std::setw(7)
           << "genus" << std::setw(11) << "boundaries"
           << "result\n";
    for (const auto& c : candidates)
    {
      const auto& r = c.result;
      const bool ok = r.surface != nullptr && c.problem.empty();
      std::string modelID;
      if (r.surface)
      {
        vtkNew<vtkTubularModelNode> node;
        node->SetName((name + " " + number(c.lower)).c_str());
        node->SetAndObservePolyData(r.surface);
        node->SetAttribute("Threshold", number(c.lower).c_str());
        scene->AddNode(node);
        if (input->GetID() && input->GetScene() == scene)
        {
          node->SetNodeReferenceID("source", input->GetID());
        }
        modelID = node->GetID();
      }
      threshold->InsertNextValue(c.lower);
      selected->InsertNextValue(static_cast<double>(r.selectedVoxels));
      kept->InsertNextValue(static_cast<double>(r.voxels));
      triangles->InsertNextValue(r.surface ? static_cast<double>(r.surface->GetNumberOfPolys())
                                           : 0.0);
      components->InsertNextValue(static_cast<int>(r.componentCount));
      genus->InsertNextValue(r.surface ? r.topology.genus : -1);
      boundaries->InsertNextValue(r.surface ? static_cast<int>(r.topology.boundaryLoopSizes.size())
                                            : 0);
      valid->InsertNextValue(ok && tubular::tubeProblems(r.topology).empty() ? 1 : 0);
      model->InsertNextValue(modelID);
      problem->InsertNextValue(c.problem);
      report << std::left << std::setw(10) << number(c.lower) << std::setw(14) << r.selectedVoxels
             << std::setw(12) << r.componentCount << std::setw(11)
             << (r.surface ? r.surface->GetNumberOfPolys() : 0) << std::setw(7)
             << (r.surface ? std::to_string(r.topology.genus) : "-") << std::setw(11)
             << (r.surface ? r.topology.boundaryLoopSizes.size() : 0)
             << (ok ? (settings.opening == SegmentationSettings::Opening::None ? "closed surface"
                                                                               : "valid tube")
                    : c.problem)
             << "\n";
    }
    for (vtkAbstractArray* column :
         std::initializer_list<vtkAbstractArray*>{threshold, selected, components, kept, triangles,
                                                  genus, boundaries, valid, model, problem})
    {
      rows->AddColumn(column);
    }
    table->SetAndObserveTable(rows);
    table->SetName((name + " thresholds").c_str());
    this->Report = report.str();
    return true;
  }
  catch (const tubular::CancelledError&)
  {
    this->ErrorMessage = "Segmentation: the run was cancelled; nothing was changed";
  }
  catch (const tubular::Error& error)
  {
    this->ErrorMessage = "Segmentation: volume '" + name + "': " + error.what();
  }
  return false;
}
