// Image files through ITK. This translation unit sees ITK and VTK, never Eigen (ITK bundles
// its own copy, and the two do not compile together).
#include "IO/ImageIO.h"

#include "Core/Errors.h"
#include "IO/AtomicFile.h"

#include <itkGDCMImageIO.h>
#include <itkGDCMImageIOFactory.h>
#include <itkGDCMSeriesFileNames.h>
#include <itkImage.h>
#include <itkImageFileReader.h>
#include <itkImageFileWriter.h>
#include <itkImageIOFactory.h>
#include <itkImageSeriesReader.h>
#include <itkImportImageFilter.h>
#include <itkMacro.h>
#include <itkMetaImageIOFactory.h>
#include <itkNiftiImageIOFactory.h>
#include <itkNrrdImageIOFactory.h>

#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkMatrix4x4.h>
#include <vtkPointData.h>
#include <vtkType.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <sstream>

namespace tubular
{

namespace
{

namespace fs = std::filesystem;

void registerImageFormats()
{
  static std::once_flag once;
  std::call_once(once,
                 []
                 {
                   // Problems are reported as errors naming the file; ITK's console warnings
                   // (e.g. "No Series were found") would only repeat them.
                   itk::Object::GlobalWarningDisplayOff();
                   itk::NrrdImageIOFactory::RegisterOneFactory();
                   itk::NiftiImageIOFactory::RegisterOneFactory();
                   itk::MetaImageIOFactory::RegisterOneFactory();
                   itk::GDCMImageIOFactory::RegisterOneFactory();
                 });
}

std::string lower(std::string text)
{
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

bool endsWith(const std::string& text, const std::string& suffix)
{
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string formatName(const itk::ImageIOBase* io)
{
  const std::string name = io->GetNameOfClass();
  if (name.find("Nrrd") != std::string::npos)
  {
    return "NRRD";
  }
  if (name.find("Nifti") != std::string::npos)
  {
    return "NIfTI";
  }
  if (name.find("Meta") != std::string::npos)
  {
    return "MetaImage";
  }
  if (name.find("GDCM") != std::string::npos)
  {
    return "DICOM";
  }
  return name;
}

using Geometry = itk::ImageBase<3>;

// IJK -> RAS from ITK's LPS origin, spacing and direction.
void placementToMatrix(const Geometry* image, vtkMatrix4x4* ijkToRas)
{
  ijkToRas->Identity();
  const auto& direction = image->GetDirection();
  const auto& spacing = image->GetSpacing();
  const auto& origin = image->GetOrigin();
  for (int r = 0; r < 3; ++r)
  {
    const double flip = r < 2 ? -1.0 : 1.0;
    for (int c = 0; c < 3; ++c)
    {
      ijkToRas->SetElement(r, c, flip * direction(r, c) * spacing[c]);
    }
    ijkToRas->SetElement(r, 3, flip * origin[r]);
  }
}

template <typename T>
vtkSmartPointer<vtkImageData> toVtk(itk::Image<T, 3>* image, int vtkType, vtkMatrix4x4* ijkToRas)
{
  const auto size = image->GetLargestPossibleRegion().GetSize();
  auto result = vtkSmartPointer<vtkImageData>::New();
  result->SetDimensions(static_cast<int>(size[0]), static_cast<int>(size[1]),
                        static_cast<int>(size[2]));
  result->AllocateScalars(vtkType, 1);
  const size_t count = static_cast<size_t>(size[0]) * size[1] * size[2];
  std::memcpy(result->GetScalarPointer(), image->GetBufferPointer(), count * sizeof(T));
  placementToMatrix(image, ijkToRas);
  return result;
}

template <typename T>
vtkSmartPointer<vtkImageData> readTyped(const std::vector<std::string>& files, int vtkType,
                                        vtkMatrix4x4* ijkToRas, itk::ImageIOBase* io)
{
  using Image = itk::Image<T, 3>;
  if (files.size() == 1)
  {
    auto reader = itk::ImageFileReader<Image>::New();
    reader->SetImageIO(io);
    reader->SetFileName(files.front());
    reader->Update();
    return toVtk<T>(reader->GetOutput(), vtkType, ijkToRas);
  }
  auto reader = itk::ImageSeriesReader<Image>::New();
  reader->SetImageIO(io);
  reader->SetFileNames(files);
  reader->Update();
  return toVtk<T>(reader->GetOutput(), vtkType, ijkToRas);
}

// The files of the largest DICOM series in `folder`.
std::vector<std::string> dicomSeries(const std::string& folder, int* seriesCount)
{
  auto names = itk::GDCMSeriesFileNames::New();
  names->SetUseSeriesDetails(true);
  names->SetDirectory(folder);
  std::vector<std::string> best;
  const auto& uids = names->GetSeriesUIDs();
  *seriesCount = static_cast<int>(uids.size());
  for (const std::string& uid : uids)
  {
    std::vector<std::string> files = names->GetFileNames(uid);
    if (files.size() > best.size())
    {
      best = std::move(files);
    }
  }
  return best;
}

template <typename T>
void writeTyped(vtkImageData* image, vtkMatrix4x4* ijkToRas, const std::string& path, bool compress)
{
  using Image = itk::Image<T, 3>;
  auto import = itk::ImportImageFilter<T, 3>::New();
  int dims[3];
  image->GetDimensions(dims);
  typename Image::SizeType size;
  typename Image::IndexType start;
  for (int d = 0; d < 3; ++d)
  {
    size[d] = static_cast<itk::SizeValueType>(dims[d]);
    start[d] = 0;
  }
  import->SetRegion(typename Image::RegionType(start, size));
  double spacing[3], origin[3];
  typename Image::DirectionType direction;
  for (int c = 0; c < 3; ++c)
  {
    double norm = 0.0;
    for (int r = 0; r < 3; ++r)
    {
      norm += ijkToRas->GetElement(r, c) * ijkToRas->GetElement(r, c);
    }
    spacing[c] = std::sqrt(norm);
    if (!(spacing[c] > 0.0))
    {
      throw InvalidInputError("'" + path + "': the image placement has a zero-length axis");
    }
    for (int r = 0; r < 3; ++r)
    {
      direction(r, c) = (r < 2 ? -1.0 : 1.0) * ijkToRas->GetElement(r, c) / spacing[c];
    }
  }
  for (int r = 0; r < 3; ++r)
  {
    origin[r] = (r < 2 ? -1.0 : 1.0) * ijkToRas->GetElement(r, 3);
  }
  import->SetSpacing(spacing);
  import->SetOrigin(origin);
  import->SetDirection(direction);
  const size_t count = static_cast<size_t>(dims[0]) * dims[1] * dims[2];
  import->SetImportPointer(static_cast<T*>(image->GetScalarPointer()), count, false);

  AtomicFile file(path);
  auto writer = itk::ImageFileWriter<Image>::New();
  writer->SetInput(import->GetOutput());
  writer->SetFileName(file.temporaryPath());
  writer->SetUseCompression(compress);
  writer->Update();
  file.commit();
}

} // namespace

bool isImagePath(const std::string& path)
{
  const std::string name = lower(path);
  for (const char* suffix : {".nrrd", ".nhdr", ".nii", ".nii.gz", ".mha", ".mhd", ".dcm"})
  {
    if (endsWith(name, suffix))
    {
      return true;
    }
  }
  std::error_code error;
  return fs::is_directory(path, error);
}

vtkSmartPointer<vtkImageData> readImage(const std::string& path, vtkMatrix4x4* ijkToRas,
                                        ImageFileInfo* info)
{
  registerImageFormats();
  std::error_code error;
  if (!fs::exists(path, error))
  {
    throw InvalidInputError("'" + path + "': no such file or folder");
  }
  try
  {
    std::vector<std::string> files;
    itk::ImageIOBase::Pointer io;
    int seriesCount = 0;
    if (fs::is_directory(path, error))
    {
      files = dicomSeries(path, &seriesCount);
      if (files.empty())
      {
        throw InvalidInputError("'" + path + "': the folder holds no DICOM series");
      }
      io = itk::GDCMImageIO::New();
    }
    else
    {
      files = {path};
      io = itk::ImageIOFactory::CreateImageIO(path.c_str(), itk::IOFileModeEnum::ReadMode);
      if (!io)
      {
        throw InvalidInputError("'" + path +
                                "': not an image this build reads (NRRD, NIfTI, MetaImage, DICOM), "
                                "or the file is damaged");
      }
    }
    io->SetFileName(files.front());
    io->ReadImageInformation();
    if (io->GetNumberOfComponents() != 1)
    {
      throw InvalidInputError("'" + path + "': has " + std::to_string(io->GetNumberOfComponents()) +
                              " values per voxel; a scalar image (one value per voxel) is needed");
    }
    const unsigned dimension = io->GetNumberOfDimensions();
    if (dimension < 2 || dimension > 4 || (dimension == 4 && io->GetDimensions(3) != 1))
    {
      throw InvalidInputError("'" + path + "': a " + std::to_string(dimension) +
                              "-dimensional image; a 2D or 3D image is needed");
    }
    using C = itk::IOComponentEnum;
    vtkSmartPointer<vtkImageData> image;
    std::string type;
    switch (io->GetComponentType())
    {
    case C::UCHAR:
      image = readTyped<unsigned char>(files, VTK_UNSIGNED_CHAR, ijkToRas, io), type = "uint8";
      break;
    case C::CHAR:
      image = readTyped<signed char>(files, VTK_SIGNED_CHAR, ijkToRas, io), type = "int8";
      break;
    case C::USHORT:
      image = readTyped<unsigned short>(files, VTK_UNSIGNED_SHORT, ijkToRas, io), type = "uint16";
      break;
    case C::SHORT:
      image = readTyped<short>(files, VTK_SHORT, ijkToRas, io), type = "int16";
      break;
    case C::UINT:
      image = readTyped<unsigned int>(files, VTK_UNSIGNED_INT, ijkToRas, io), type = "uint32";
      break;
    case C::INT:
      image = readTyped<int>(files, VTK_INT, ijkToRas, io), type = "int32";
      break;
    case C::FLOAT:
      image = readTyped<float>(files, VTK_FLOAT, ijkToRas, io), type = "float";
      break;
    case C::DOUBLE:
    case C::LONG:
    case C::ULONG:
    case C::LONGLONG:
    case C::ULONGLONG:
      image = readTyped<double>(files, VTK_DOUBLE, ijkToRas, io), type = "double";
      break;
    default:
      throw InvalidInputError("'" + path + "': voxels of an unsupported type (" +
                              itk::ImageIOBase::GetComponentTypeAsString(io->GetComponentType()) +
                              ")");
    }
    if (info)
    {
      info->format = formatName(io);
      info->componentType = type;
      int dims[3];
      image->GetDimensions(dims);
      info->fileDimension = dimension == 2 || (files.size() == 1 && dims[2] == 1) ? 2 : 3;
      info->sliceFiles = static_cast<int>(files.size());
      std::ostringstream text;
      text << info->format << " " << dims[0] << " x " << dims[1] << " x " << dims[2] << " " << type
           << ", spacing";
      for (int c = 0; c < 3; ++c)
      {
        const double s = std::hypot(ijkToRas->GetElement(0, c), ijkToRas->GetElement(1, c),
                                    ijkToRas->GetElement(2, c));
        text << (c ? " x " : " ") << s;
      }
      text << " mm";
      if (files.size() > 1)
      {
        text << " (" << files.size() << " slices";
        if (seriesCount > 1)
        {
          text << ", the largest of " << seriesCount << " series";
        }
        text << ")";
      }
      info->description = text.str();
    }
    return image;
  }
  catch (const itk::ExceptionObject& exception)
  {
    throw InvalidInputError("'" + path + "': could not be read (" +
                            std::string(exception.GetDescription()) + ")");
  }
}

void writeImage(vtkImageData* image, vtkMatrix4x4* ijkToRas, const std::string& path)
{
  registerImageFormats();
  if (!image || !image->GetPointData()->GetScalars() || image->GetNumberOfScalarComponents() != 1)
  {
    throw InvalidInputError("'" + path + "': only a scalar image can be written");
  }
  const std::string name = lower(path);
  bool compress = false;
  if (endsWith(name, ".nrrd") || endsWith(name, ".nii.gz") || endsWith(name, ".mha"))
  {
    compress = true;
  }
  else if (!endsWith(name, ".nii"))
  {
    throw InvalidInputError("'" + path + "': images are written as .nrrd, .nii.gz, .nii or .mha");
  }
  try
  {
    switch (image->GetScalarType())
    {
    case VTK_UNSIGNED_CHAR:
      return writeTyped<unsigned char>(image, ijkToRas, path, compress);
    case VTK_CHAR:
    case VTK_SIGNED_CHAR:
      return writeTyped<signed char>(image, ijkToRas, path, compress);
    case VTK_UNSIGNED_SHORT:
      return writeTyped<unsigned short>(image, ijkToRas, path, compress);
    case VTK_SHORT:
      return writeTyped<short>(image, ijkToRas, path, compress);
    case VTK_UNSIGNED_INT:
      return writeTyped<unsigned int>(image, ijkToRas, path, compress);
    case VTK_INT:
      return writeTyped<int>(image, ijkToRas, path, compress);
    case VTK_FLOAT:
      return writeTyped<float>(image, ijkToRas, path, compress);
    case VTK_DOUBLE:
      return writeTyped<double>(image, ijkToRas, path, compress);
    default:
      throw InvalidInputError("'" + path + "': voxels of type " +
                              std::string(image->GetScalarTypeAsString()) + " cannot be written");
    }
  }
  catch (const itk::ExceptionObject& exception)
  {
    throw InvalidInputError("'" + path + "': could not be written (" +
                            std::string(exception.GetDescription()) + ")");
  }
}

} // namespace tubular
