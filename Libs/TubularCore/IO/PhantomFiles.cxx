#include "IO/PhantomFiles.h"

#include "Core/Errors.h"
#include "IO/AtomicFile.h"
#include "IO/ImageConversion.h"
#include "IO/ImageIO.h"

#include <vtkImageData.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>

#include <filesystem>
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

} // namespace tubular
