#include "IO/PhantomFiles.h"

#include "Core/Errors.h"
#include "IO/AtomicFile.h"
#include "IO/ImageConversion.h"
#include "IO/ImageIO.h"
#include "IO/MarkupsIO.h"
#include "IO/MeshConversion.h"
#include "IO/MeshIO.h"
#include "Phantoms/RegistrationPhantoms.h"
#include "Scene/vtkTubularMarkupsNode.h"

#include <vtkCellData.h>
#include <vtkCleanPolyData.h>
#include <vtkImageData.h>
#include <vtkIntArray.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkPolyData.h>

#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <sstream>

namespace tubular
{

std::vector<phantoms::ClavicleSubject> writeClaviclePopulation(const std::string& folder, int count,
                                                               double spacing, std::uint64_t seed)
{
  namespace fs = std::filesystem;
  std::error_code error;
  fs::create_directories(folder, error);
  if (!fs::is_directory(folder, error))
  {
    throw InvalidInputError("cannot create the folder '" + folder + "'");
  }
  const auto subjects = phantoms::claviclePopulation(count, spacing, seed);
  std::ostringstream table;
  table << "id,side,group,pair\n";
  for (const auto& s : subjects)
  {
    const phantoms::ClaviclePhantom bone = phantoms::claviclePhantom(s.spec);
    vtkNew<vtkMatrix4x4> ijkToRas;
    vtkSmartPointer<vtkImageData> image = toImageData(bone.image, ijkToRas);
    writeImage(image, ijkToRas, (fs::path(folder) / (s.id + ".nrrd")).string());
    table << s.id << "," << s.spec.side << "," << s.group << "," << s.pair << "\n";
  }
  writeFileAtomically((fs::path(folder) / "subjects.csv").string(), {table.str()});
  return subjects;
}

std::string featureTubeId(int index, int count)
{
  const int digits = std::max(2, static_cast<int>(std::to_string(count).size()));
  std::ostringstream id;
  id << "tube-" << std::setw(digits) << std::setfill('0') << index + 1;
  return id.str();
}

std::vector<phantoms::FeatureTube> writeFeatureTubePopulation(const std::string& folder,
                                                              const phantoms::FeatureTubeSpec& spec)
{
  namespace fs = std::filesystem;
  std::error_code error;
  fs::create_directories(folder, error);
  if (!fs::is_directory(folder, error))
  {
    throw InvalidInputError("cannot create the folder '" + folder + "'");
  }
  const std::vector<phantoms::FeatureTube> tubes = phantoms::featureTubePopulation(spec);
  std::ostringstream subjects, features;
  subjects << "id,group\n";
  features << "id,bump_top,swelling_crest,length,bump_at,swelling_at,bump_end_up\n";
  features << std::setprecision(10);
  const auto lps = [](const Eigen::Vector3d& p)
  {
    std::ostringstream out;
    out << std::setprecision(10) << -p.x() << " " << -p.y() << " " << p.z();
    return out.str();
  };
  for (int i = 0; i < spec.count; ++i)
  {
    const phantoms::FeatureTube& tube = tubes[i];
    const std::string id = featureTubeId(i, spec.count);
    writeSurface(toPolyData(tube.mesh), (fs::path(folder) / (id + ".vtp")).string(),
                 CoordinateSystem::LPS);
    subjects << id << "," << static_cast<char>('A' + tube.group) << "\n";
    features << id << "," << lps(tube.bumpTop) << "," << lps(tube.swellingCrest) << ","
             << tube.length << "," << tube.bumpAt << "," << tube.swellingAt << ","
             << (tube.bumpEndUp ? 1 : 0) << "\n";
  }
  writeFileAtomically((fs::path(folder) / "subjects.csv").string(), {subjects.str()});
  writeFileAtomically((fs::path(folder) / "features.csv").string(), {features.str()});
  return tubes;
}

int writeSupineProneScans(const std::string& folder, int vertices, int proneVertices,
                          bool collapsed)
{
  namespace fs = std::filesystem;
  if (vertices < 5000 || vertices > 4000000)
  {
    throw InvalidInputError("the supine scan needs from 5,000 to 4,000,000 vertices, not " +
                            std::to_string(vertices));
  }
  std::error_code error;
  fs::create_directories(folder, error);
  if (!fs::is_directory(folder, error))
  {
    throw InvalidInputError("cannot create the folder '" + folder + "'");
  }
  phantoms::DetectionColonSpec spec;
  spec.length = 520.0;
  spec.radius = 19.0;
  spec.polyps = 8;
  spec.seed = 5;
  const phantoms::ColonMaterial material = phantoms::colonMaterial(spec);
  auto [supine, prone] = phantoms::supineAndPronePlacements(
      vertices, proneVertices > 0 ? proneVertices : vertices * 3 / 4, true);
  if (collapsed)
  {
    // Each stretch around a polyp, which the prone then does not hold.
    const double half = 20.0 / spec.length;
    for (const size_t k : {size_t(2), size_t(5)})
    {
      const double at = std::clamp(material.polyps[k].position, prone.from + 0.1, prone.to - 0.1);
      prone.collapsed.push_back({at - half, at + half});
    }
  }
  const phantoms::ColonScan a = phantoms::placeColonScan(material, supine);
  const phantoms::ColonScan b = phantoms::placeColonScan(material, prone);
  vtkNew<vtkTubularMarkupsNode> supinePolyps, pronePolyps;
  int count = 0;
  for (size_t k = 0; k < material.polyps.size(); ++k)
  {
    const double s = material.polyps[k].position;
    if (!a.holds(s) || s < prone.from || s > prone.to)
    {
      continue;
    }
    ++count;
    const std::string label = "polyp " + std::to_string(k + 1);
    std::ostringstream description;
    description << std::fixed << std::setprecision(1) << material.polyps[k].size << " mm";
    for (auto& [node, scan] :
         {std::pair<vtkTubularMarkupsNode*, const phantoms::ColonScan*>{supinePolyps.Get(), &a},
          {pronePolyps.Get(), &b}})
    {
      if (!scan->holds(s))
      {
        continue;
      }
      const Eigen::Vector3d& p = scan->polypTops[k];
      const int id = node->AddControlPoint(p.x(), p.y(), p.z(), label.c_str());
      node->SetNthControlPointDescription(id, description.str().c_str());
    }
  }
  writeSurface(toPolyData(a.mesh), (fs::path(folder) / "supine.vtk").string(),
               CoordinateSystem::LPS);
  vtkSmartPointer<vtkPolyData> proneSurface = toPolyData(b.mesh);
  if (collapsed)
  {
    // The collapsed faces dropped, the others numbered by segment along the colon.
    TriangleMesh kept;
    kept.V = b.mesh.V;
    std::vector<int> segment;
    for (int f = 0; f < b.mesh.faceCount(); ++f)
    {
      if (b.faceSegment[f] > 0)
      {
        segment.push_back(b.faceSegment[f]);
      }
    }
    kept.F.resize(static_cast<Eigen::Index>(segment.size()), 3);
    Eigen::Index row = 0;
    for (int f = 0; f < b.mesh.faceCount(); ++f)
    {
      if (b.faceSegment[f] > 0)
      {
        kept.F.row(row++) = b.mesh.F.row(f);
      }
    }
    proneSurface = toPolyData(kept);
    vtkNew<vtkIntArray> segments;
    segments->SetName("Segment");
    for (int value : segment)
    {
      segments->InsertNextValue(value);
    }
    proneSurface->GetCellData()->AddArray(segments);
    vtkNew<vtkCleanPolyData> clean;
    clean->SetInputData(proneSurface);
    clean->PointMergingOff();
    clean->Update();
    proneSurface = clean->GetOutput();
  }
  writeSurface(proneSurface, (fs::path(folder) / "prone.vtk").string(), CoordinateSystem::LPS);
  writeMarkups(supinePolyps, (fs::path(folder) / "supine-polyps.mrk.json").string());
  writeMarkups(pronePolyps, (fs::path(folder) / "prone-polyps.mrk.json").string());
  return count;
}

} // namespace tubular
