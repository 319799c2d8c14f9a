// Image files through ITK. This translation unit sees ITK and VTK, never Eigen (ITK bundles
// its own copy, and the two do not compile together).
#include "IO/ImageIO.h"

#include "Core/Errors.h"
#include "IO/AtomicFile.h"
#include "IO/FileProblem.h"
#include "IO/ImageFileCheck.h"

#include <gdcmAttribute.h>
#include <gdcmDataSet.h>
#include <gdcmReader.h>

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
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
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

// The files of the largest DICOM series in `folder`, or of the series `wanted`.
std::vector<std::string> dicomSeries(const std::string& folder, int* seriesCount,
                                     const std::string& wanted = "")
{
  auto names = itk::GDCMSeriesFileNames::New();
  names->SetUseSeriesDetails(true);
  names->SetDirectory(folder);
  std::vector<std::string> best;
  const auto& uids = names->GetSeriesUIDs();
  *seriesCount = static_cast<int>(uids.size());
  if (!wanted.empty())
  {
    if (std::find(uids.begin(), uids.end(), wanted) == uids.end())
    {
      throw InvalidInputError("'" + folder + "': the folder holds no DICOM series '" + wanted +
                              "' (it holds " + std::to_string(uids.size()) + " series)");
    }
    return names->GetFileNames(wanted);
  }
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

// What a DICOM file says about its slice, for the checks of a series.
struct DicomSlice
{
  std::string file;
  unsigned rows = 0, columns = 0;
  std::array<double, 3> position{};
  std::array<double, 6> orientation{1, 0, 0, 0, 1, 0};
  bool hasPosition = false;
};

template <std::uint16_t Group, std::uint16_t Element>
bool hasElement(const gdcm::DataSet& data)
{
  return data.FindDataElement(gdcm::Tag(Group, Element)) &&
         !data.GetDataElement(gdcm::Tag(Group, Element)).IsEmpty();
}

// Reads one DICOM file's header and checks that its pixel data hold its rows x columns x
// frames; throws InvalidInputError naming the file.
// The bytes of the pixel data element (7FE0,0010) of at least `needed` bytes that `file` holds:
// gdcm reads a file cut inside its pixel data as whole, its declared length kept. Found by its
// tag with an explicit OW/OB value representation, or an implicit length of the image's size
// (so that an icon's pixel data, or bytes inside other values, do not count). Encapsulated
// (compressed) pixel data and files where the element is not found give `needed`: the decoder
// checks those.
std::uint64_t pixelBytesInFile(const std::string& file, std::uint64_t needed)
{
  // The element starts after the header, within the first MiB of any file seen in practice.
  std::error_code error;
  const std::uint64_t size = fs::file_size(file, error);
  if (error)
  {
    return needed;
  }
  std::ifstream in(file, std::ios::binary);
  std::string bytes(static_cast<size_t>(std::min<std::uint64_t>(size, 1 << 20)), '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  bytes.resize(static_cast<size_t>(std::max<std::streamsize>(0, in.gcount())));
  const std::string tag("\xE0\x7F\x10\x00", 4);
  const auto u32 = [&](size_t at)
  {
    return static_cast<std::uint64_t>(static_cast<unsigned char>(bytes[at])) |
           static_cast<std::uint64_t>(static_cast<unsigned char>(bytes[at + 1])) << 8 |
           static_cast<std::uint64_t>(static_cast<unsigned char>(bytes[at + 2])) << 16 |
           static_cast<std::uint64_t>(static_cast<unsigned char>(bytes[at + 3])) << 24;
  };
  for (size_t at = bytes.find(tag, 128); at != std::string::npos; at = bytes.find(tag, at + 1))
  {
    if (at + 12 <= bytes.size() &&
        (bytes.compare(at + 4, 2, "OW") == 0 || bytes.compare(at + 4, 2, "OB") == 0))
    {
      const std::uint64_t length = u32(at + 8);
      if (length == 0xFFFFFFFFu)
      {
        return needed;
      }
      if (length >= needed)
      {
        return std::min<std::uint64_t>(length, size - (at + 12));
      }
    }
    else if (at + 8 <= bytes.size())
    {
      const std::uint64_t length = u32(at + 4);
      if (length == needed || length == needed + 1)
      {
        return std::min<std::uint64_t>(length, size - (at + 8));
      }
    }
  }
  return needed;
}

DicomSlice readDicomSlice(const std::string& file)
{
  gdcm::Reader reader;
  reader.SetFileName(file.c_str());
  if (!reader.Read())
  {
    throw InvalidInputError("'" + file + "': not a DICOM file, or it is damaged");
  }
  const gdcm::DataSet& data = reader.GetFile().GetDataSet();
  DicomSlice slice;
  slice.file = file;
  if (!hasElement<0x0028, 0x0010>(data) || !hasElement<0x0028, 0x0011>(data) ||
      !hasElement<0x7fe0, 0x0010>(data))
  {
    throw InvalidInputError("'" + file +
                            "': a DICOM file without an image (no rows, columns or "
                            "pixel data)");
  }
  gdcm::Attribute<0x0028, 0x0010> rows;
  gdcm::Attribute<0x0028, 0x0011> columns;
  rows.SetFromDataSet(data);
  columns.SetFromDataSet(data);
  slice.rows = rows.GetValue();
  slice.columns = columns.GetValue();
  unsigned bits = 16, samples = 1, frames = 1;
  if (hasElement<0x0028, 0x0100>(data))
  {
    gdcm::Attribute<0x0028, 0x0100> allocated;
    allocated.SetFromDataSet(data);
    bits = allocated.GetValue();
  }
  if (hasElement<0x0028, 0x0002>(data))
  {
    gdcm::Attribute<0x0028, 0x0002> perPixel;
    perPixel.SetFromDataSet(data);
    samples = perPixel.GetValue();
  }
  if (hasElement<0x0028, 0x0008>(data))
  {
    gdcm::Attribute<0x0028, 0x0008> count;
    count.SetFromDataSet(data);
    frames = static_cast<unsigned>(std::max(1, count.GetValue()));
  }
  if (slice.rows == 0 || slice.columns == 0 || bits == 0 || bits > 64 || samples == 0)
  {
    throw InvalidInputError("'" + file + "': the DICOM image is " + std::to_string(slice.rows) +
                            " x " + std::to_string(slice.columns) + " pixels of " +
                            std::to_string(bits) + " bits; nothing to read");
  }
  const gdcm::DataElement& pixels = data.GetDataElement(gdcm::Tag(0x7fe0, 0x0010));
  if (const gdcm::ByteValue* raw = pixels.GetByteValue())
  {
    const std::uint64_t needed = static_cast<std::uint64_t>(slice.rows) * slice.columns * frames *
                                 samples * ((bits + 7) / 8);
    const std::uint64_t stored =
        std::min<std::uint64_t>(raw->GetLength(), pixelBytesInFile(file, needed));
    if (stored < needed)
    {
      throw InvalidInputError(
          "'" + file + "': the DICOM pixel data are truncated: " + std::to_string(slice.rows) +
          " x " + std::to_string(slice.columns) + " pixels need " + std::to_string(needed) +
          " bytes but " + std::to_string(stored) + " are there");
    }
  }
  if (hasElement<0x0020, 0x0032>(data))
  {
    gdcm::Attribute<0x0020, 0x0032> position;
    position.SetFromDataSet(data);
    for (int k = 0; k < 3; ++k)
    {
      slice.position[k] = position[k];
    }
    slice.hasPosition = true;
  }
  if (hasElement<0x0020, 0x0037>(data))
  {
    gdcm::Attribute<0x0020, 0x0037> orientation;
    orientation.SetFromDataSet(data);
    for (int k = 0; k < 6; ++k)
    {
      slice.orientation[k] = orientation[k];
    }
  }
  if (hasElement<0x0028, 0x0030>(data))
  {
    gdcm::Attribute<0x0028, 0x0030> spacing;
    spacing.SetFromDataSet(data);
    for (int k = 0; k < 2; ++k)
    {
      if (!std::isfinite(spacing[k]) || spacing[k] <= 0.0)
      {
        throw InvalidInputError("'" + file + "': the DICOM pixel spacing is not a positive number");
      }
    }
  }
  for (double value : slice.position)
  {
    if (!std::isfinite(value))
    {
      throw InvalidInputError("'" + file + "': the DICOM image position is not a number");
    }
  }
  return slice;
}

// The slices of a series agree in size and lie at distinct, evenly spaced positions, so that
// the volume ITK assembles has the spacing it reports.
void checkDicomSeries(const std::string& folder, const std::vector<std::string>& files,
                      int seriesCount)
{
  std::vector<DicomSlice> slices;
  for (const std::string& file : files)
  {
    slices.push_back(readDicomSlice(file));
  }
  if (slices.size() < 2)
  {
    return;
  }
  for (const DicomSlice& slice : slices)
  {
    if (slice.rows != slices.front().rows || slice.columns != slices.front().columns)
    {
      throw InvalidInputError("'" + folder + "': the DICOM slice '" + slice.file + "' is " +
                              std::to_string(slice.rows) + " x " + std::to_string(slice.columns) +
                              " pixels where '" + slices.front().file + "' is " +
                              std::to_string(slices.front().rows) + " x " +
                              std::to_string(slices.front().columns));
    }
    if (!slice.hasPosition)
    {
      throw InvalidInputError("'" + folder + "': the DICOM slice '" + slice.file +
                              "' has no image position, so the slices cannot be placed");
    }
  }
  const auto& o = slices.front().orientation;
  const std::array<double, 3> normal = {o[1] * o[5] - o[2] * o[4], o[2] * o[3] - o[0] * o[5],
                                        o[0] * o[4] - o[1] * o[3]};
  std::vector<std::pair<double, const DicomSlice*>> along;
  for (const DicomSlice& slice : slices)
  {
    along.emplace_back(normal[0] * slice.position[0] + normal[1] * slice.position[1] +
                           normal[2] * slice.position[2],
                       &slice);
  }
  std::sort(along.begin(), along.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<double> steps;
  for (size_t k = 1; k < along.size(); ++k)
  {
    steps.push_back(along[k].first - along[k - 1].first);
  }
  std::vector<double> sorted = steps;
  std::sort(sorted.begin(), sorted.end());
  const double typical = sorted[sorted.size() / 2];
  for (size_t k = 0; k < steps.size(); ++k)
  {
    const std::string pair =
        "'" + along[k].second->file + "' and '" + along[k + 1].second->file + "'";
    if (steps[k] < 1e-3)
    {
      throw InvalidInputError("'" + folder + "': the DICOM slices " + pair +
                              " lie at the same position");
    }
    if (std::abs(steps[k] - typical) > 0.05 * typical + 1e-3)
    {
      std::ostringstream text;
      text << "'" << folder << "': the DICOM slices " << pair << " are " << steps[k]
           << " mm apart where the others are " << typical
           << " mm (a missing slice or an uneven series";
      if (seriesCount > 1)
      {
        text << "; the folder holds " << seriesCount << " series and this is the largest";
      }
      text << ")";
      throw InvalidInputError(text.str());
    }
  }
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
  // ITK's writers do not all notice a full disk or a file size limit: the file must hold the
  // voxels its header announces before it takes the final name.
  try
  {
    detail::checkImageFile(file.temporaryPath());
  }
  catch (const InvalidInputError& problem)
  {
    throw InvalidInputError("'" + path + "': could not be written completely (" + problem.what() +
                            ")");
  }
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
                                        ImageFileInfo* info, const std::string& seriesUid)
{
  registerImageFormats();
  std::error_code error;
  requireReadable(path, PathKind::FileOrFolder);
  try
  {
    std::vector<std::string> files;
    itk::ImageIOBase::Pointer io;
    int seriesCount = 0;
    if (fs::is_directory(path, error))
    {
      files = dicomSeries(path, &seriesCount, seriesUid);
      if (!seriesUid.empty())
      {
        seriesCount = 1; // one chosen series: the checks speak of it alone
      }
      if (files.empty())
      {
        throw InvalidInputError("'" + path + "': the folder holds no DICOM series");
      }
      checkDicomSeries(path, files, seriesCount);
      io = itk::GDCMImageIO::New();
    }
    else
    {
      try
      {
        detail::checkImageFile(path);
      }
      catch (const InvalidInputError& problem)
      {
        throw InvalidInputError("'" + path + "': " + problem.what());
      }
      if (endsWith(lower(path), ".dcm"))
      {
        readDicomSlice(path);
      }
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
    std::string reason = exception.GetDescription() ? exception.GetDescription() : "";
    while (!reason.empty() && std::isspace(static_cast<unsigned char>(reason.back())))
    {
      reason.pop_back();
    }
    throw InvalidInputError(
        "'" + path + "': could not be read (" +
        (reason.empty() ? std::string("the file is damaged or not an image") : reason) + ")");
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

std::vector<DicomSeriesInfo> listDicomSeries(const std::string& folder)
{
  std::error_code error;
  if (!fs::is_directory(folder, error))
  {
    throw InvalidInputError("'" + folder + "': not a folder");
  }
  std::vector<DicomSeriesInfo> series;
  try
  {
    auto names = itk::GDCMSeriesFileNames::New();
    names->SetUseSeriesDetails(true);
    names->SetDirectory(folder);
    for (const std::string& uid : names->GetSeriesUIDs())
    {
      series.push_back({uid, static_cast<int>(names->GetFileNames(uid).size())});
    }
  }
  catch (const itk::ExceptionObject& e)
  {
    throw InvalidInputError("'" + folder +
                            "': the DICOM files cannot be listed: " + e.GetDescription());
  }
  std::stable_sort(series.begin(), series.end(),
                   [](const DicomSeriesInfo& a, const DicomSeriesInfo& b)
                   { return a.files > b.files; });
  return series;
}

} // namespace tubular
