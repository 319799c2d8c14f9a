#include "vtkPolypCandidatesLogic.h"

#include "Core/Cancel.h"
#include "Core/Errors.h"
#include "Detection/PolypDetection.h"
#include "IO/MeshConversion.h"
#include "Scene/ParameterValues.h"
#include "Scene/vtkTubularMarkupsNode.h"
#include "Scene/vtkTubularModelNode.h"
#include "Scene/vtkTubularParameterNode.h"

#include <vtkCellData.h>
#include <vtkCommand.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkTriangleFilter.h>

#include <algorithm>
#include <iomanip>
#include <sstream>
#include <vector>

vtkStandardNewMacro(vtkPolypCandidatesLogic);

vtkPolypCandidatesLogic::vtkPolypCandidatesLogic() = default;
vtkPolypCandidatesLogic::~vtkPolypCandidatesLogic() = default;

void vtkPolypCandidatesLogic::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Candidates: " << this->Candidates << "\n";
}

const char* vtkPolypCandidatesLogic::GetParameterNames()
{
  static const std::string names =
      std::string(MinimumSizeParameter) + "," + SensitivityParameter + "," + SegmentParameter;
  return names.c_str();
}

void vtkPolypCandidatesLogic::SetDefaultParameters(vtkTubularParameterNode* parameters)
{
  if (!parameters)
  {
    return;
  }
  parameters->SetModuleName("PolypCandidates");
  for (const auto& [name, value] : {std::pair<const char*, const char*>{MinimumSizeParameter, "6"},
                                    {SensitivityParameter, "medium"},
                                    {SegmentParameter, "0"}})
  {
    if (!parameters->HasParameter(name))
    {
      parameters->SetParameter(name, value);
    }
  }
}

bool vtkPolypCandidatesLogic::Fail(const std::string& message)
{
  this->ErrorMessage = "PolypCandidates: " + message;
  return false;
}

void vtkPolypCandidatesLogic::SetProgress(double fraction, const std::string& text)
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

vtkSmartPointer<vtkDoubleArray> pointArray(const char* name, vtkIdType count)
{
  auto array = vtkSmartPointer<vtkDoubleArray>::New();
  array->SetName(name);
  array->SetNumberOfTuples(count);
  array->FillValue(0.0);
  return array;
}

} // namespace

bool vtkPolypCandidatesLogic::Detect(vtkTubularModelNode* input,
                                     vtkTubularParameterNode* parameters,
                                     vtkTubularMarkupsNode* candidates,
                                     vtkTubularModelNode* outputModel)
{
  const tubular::ClearOnExit clearCancel(this->CancelRequested);
  this->ErrorMessage.clear();
  if (!input || !input->GetPolyData())
  {
    return this->Fail("no input model");
  }
  if (!candidates)
  {
    return this->Fail("no output node for the candidates");
  }
  const std::string name =
      std::string("input '") + (input->GetName() ? input->GetName() : "") + "': ";
  const auto get = [parameters](const char* key) -> const char*
  { return parameters ? parameters->GetParameter(key) : nullptr; };
  try
  {
    tubular::PolypDetectionOptions options;
    const auto minimum = tubular::parseNumbers(get(MinimumSizeParameter), "MinimumSize", 1);
    if (!minimum.empty())
    {
      if (!(minimum[0] >= 0.0 && minimum[0] <= 100.0))
      {
        throw tubular::InvalidInputError("MinimumSize must be from 0 to 100 mm, not " +
                                         std::string(get(MinimumSizeParameter)));
      }
      options.minimumSize = minimum[0];
    }
    const std::string sensitivity = get(SensitivityParameter) ? get(SensitivityParameter) : "";
    if (sensitivity == "low")
    {
      options.sensitivity = 1;
    }
    else if (sensitivity == "high")
    {
      options.sensitivity = 3;
    }
    else if (!sensitivity.empty() && sensitivity != "medium")
    {
      throw tubular::InvalidInputError("Sensitivity must be low, medium or high, not '" +
                                       sensitivity + "'");
    }
    // The segments to search: each on its own (its own inside and openings).
    vtkPolyData* whole = input->GetPolyData();
    const int segments = tubular::segmentCount(whole);
    const std::string segmentText = get(SegmentParameter) ? get(SegmentParameter) : "";
    std::vector<int> chosen;
    if (segments > 1 && (segmentText.empty() || segmentText == "0"))
    {
      for (int s = 1; s <= segments; ++s)
      {
        chosen.push_back(s);
      }
    }
    else
    {
      (void)tubular::chosenSegment(whole, segmentText.c_str()); // checks the number
      chosen.push_back(segmentText.empty() ? 0 : std::atoi(segmentText.c_str()));
    }

    struct Found
    {
      tubular::PolypCandidate candidate;
      int segment;
    };
    std::vector<Found> found;
    vtkSmartPointer<vtkPolyData> model;
    if (outputModel)
    {
      model = vtkSmartPointer<vtkPolyData>::New();
      model->DeepCopy(whole);
    }
    const vtkIdType points = whole->GetNumberOfPoints();
    auto shapeIndex = pointArray("ShapeIndex", points);
    auto curvedness = pointArray("Curvedness", points);
    auto likelihood = pointArray("PolypLikelihood", points);
    int regions = 0;
    std::ostringstream dropped;
    for (size_t k = 0; k < chosen.size(); ++k)
    {
      const int segment = chosen[k];
      vtkSmartPointer<vtkPolyData> part = segment > 0 && segments > 0
                                              ? tubular::segmentOf(whole, segment)
                                              : vtkSmartPointer<vtkPolyData>(whole);
      vtkNew<vtkTriangleFilter> triangles;
      triangles->SetInputData(part);
      triangles->PassLinesOff();
      triangles->PassVertsOff();
      triangles->Update();
      const tubular::TriangleMesh mesh = tubular::toTriangleMesh(triangles->GetOutput());
      const double start = static_cast<double>(k) / chosen.size(), span = 1.0 / chosen.size();
      const std::string which = chosen.size() > 1 ? " (segment " + std::to_string(segment) +
                                                        " of " + std::to_string(segments) + ")"
                                                  : "";
      options.progress = [&](double fraction, const std::string& stage)
      { this->SetProgress(start + span * fraction, stage + which); };
      const tubular::PolypDetection detection = tubular::detectPolyps(mesh, options);
      regions += detection.regions;
      for (const tubular::PolypCandidate& candidate : detection.candidates)
      {
        found.push_back({candidate, segment});
      }
      if (model)
      {
        // The part's points are the whole's where it is the whole, else found by position.
        const bool same = part.Get() == whole;
        for (int v = 0; v < mesh.vertexCount(); ++v)
        {
          vtkIdType id = v;
          if (!same)
          {
            id = model->FindPoint(mesh.V(v, 0), mesh.V(v, 1), mesh.V(v, 2));
          }
          if (id >= 0 && id < points)
          {
            shapeIndex->SetValue(id, detection.curvature.shapeIndex[v]);
            curvedness->SetValue(id, detection.curvature.curvedness[v]);
            likelihood->SetValue(id, detection.likelihood[v]);
          }
        }
      }
      dropped << (k ? "; " : "")
              << (chosen.size() > 1 ? "segment " + std::to_string(segment) + ": " : "")
              << detection.regions << " cap-like regions, " << detection.candidates.size()
              << " candidates; dropped " << detection.notIsolated << " not isolated (folds, "
              << "teniae), " << detection.elongated << " elongated, " << detection.tooFlat
              << " flat, " << detection.tooSmall << " under the minimum size, "
              << detection.nearAnOpening << " at an opening";
    }
    std::stable_sort(found.begin(), found.end(),
                     [](const Found& a, const Found& b)
                     { return a.candidate.score > b.candidate.score; });

    candidates->SetMarkupType("Fiducial");
    candidates->RemoveAllControlPoints();
    for (size_t i = 0; i < found.size(); ++i)
    {
      const tubular::PolypCandidate& c = found[i].candidate;
      const int id = candidates->AddControlPoint(c.top.x(), c.top.y(), c.top.z(),
                                                 std::to_string(i + 1).c_str());
      std::ostringstream description;
      description << std::fixed << std::setprecision(1) << "size " << c.size << " mm, height "
                  << c.height << " mm, score " << std::setprecision(2) << c.score;
      if (chosen.size() > 1)
      {
        description << " (segment " << found[i].segment << ")";
      }
      candidates->SetNthControlPointDescription(id, description.str().c_str());
    }
    if (model)
    {
      model->GetPointData()->AddArray(shapeIndex);
      model->GetPointData()->AddArray(curvedness);
      model->GetPointData()->AddArray(likelihood);
      outputModel->SetAndObservePolyData(model);
    }
    this->Candidates = static_cast<int>(found.size());
    this->Regions = regions;
    std::ostringstream report;
    report << found.size() << " polyp candidate" << (found.size() == 1 ? "" : "s") << " of "
           << options.minimumSize
           << " mm or more, to the 1 mm the size is measured to (sensitivity "
           << (sensitivity.empty() ? "medium" : sensitivity) << ")\n";
    for (size_t i = 0; i < found.size(); ++i)
    {
      const tubular::PolypCandidate& c = found[i].candidate;
      report << std::fixed << std::setprecision(1) << "  " << i + 1 << ": (" << c.top.x() << ", "
             << c.top.y() << ", " << c.top.z() << ") RAS, size " << c.size << " mm, height "
             << c.height << " mm, score " << std::setprecision(2) << c.score << "\n";
    }
    report << "Examined: " << dropped.str() << "\n";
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
    return this->Fail(name + error.what());
  }
}
