#include "IO/PhantomFiles.h"

#include "Core/Errors.h"
#include "IO/AtomicFile.h"
#include "IO/ImageConversion.h"
#include "IO/ImageIO.h"
#include "IO/MeshConversion.h"
#include "IO/MeshIO.h"

#include <vtkImageData.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkPolyData.h>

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

} // namespace tubular
