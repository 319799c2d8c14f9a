// A DICOM series written slice by slice with ITK's GDCM writer (this test's own fixture) is read
// back from its folder with its values and placement. This file sees ITK, never Eigen.
#include "Core/Errors.h"
#include "IO/ImageIO.h"

#include <itkGDCMImageIO.h>
#include <itkImage.h>
#include <itkImageFileWriter.h>
#include <itkMetaDataObject.h>

#include <vtkImageData.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <unistd.h>

namespace fs = std::filesystem;

namespace
{

constexpr int kNx = 20, kNy = 16, kNz = 6;
constexpr double kSpacing[3] = {0.7, 0.8, 2.5};

short voxelValue(int i, int j, int k)
{
  return static_cast<short>(-1000 + 37 * i + 11 * j + 101 * k);
}

// How to spoil a series: a slice left out, a slice written at another slice's position, a
// slice of another size.
struct SeriesDefects
{
  int missingSlice = -1;
  int sliceAtPreviousPosition = -1;
  int smallerSlice = -1;
};

// The LPS position of slice k.
std::array<double, 3> slicePosition(int k, const itk::Image<short, 3>::DirectionType& direction)
{
  return {10.0 + k * kSpacing[2] * direction(0, 2), -20.0 + k * kSpacing[2] * direction(1, 2),
          30.0 + k * kSpacing[2] * direction(2, 2)};
}

itk::Image<short, 3>::DirectionType seriesDirection()
{
  const double c = std::cos(M_PI / 6.0), s = std::sin(M_PI / 6.0);
  itk::Image<short, 3>::DirectionType direction;
  direction.SetIdentity();
  direction(0, 0) = c;
  direction(1, 0) = s;
  direction(0, 1) = -s;
  direction(1, 1) = c;
  return direction;
}

// Writes the volume as one DICOM file per slice: LPS origin (10, -20, 30), a direction turned by
// 30 degrees about the patient's long axis.
void writeSeries(const fs::path& folder, const SeriesDefects& defects = {})
{
  using Slice = itk::Image<short, 3>;
  const Slice::DirectionType direction = seriesDirection();
  for (int k = 0; k < kNz; ++k)
  {
    if (k == defects.missingSlice)
    {
      continue;
    }
    auto slice = Slice::New();
    const int columns = k == defects.smallerSlice ? kNx - 4 : kNx;
    Slice::SizeType size = {{static_cast<itk::SizeValueType>(columns), kNy, 1}};
    slice->SetRegions(size);
    slice->Allocate();
    const double spacing[3] = {kSpacing[0], kSpacing[1], kSpacing[2]};
    slice->SetSpacing(spacing);
    slice->SetDirection(direction);
    const auto position =
        slicePosition(k == defects.sliceAtPreviousPosition ? k - 1 : k, direction);
    const double origin[3] = {position[0], position[1], position[2]};
    slice->SetOrigin(origin);
    for (int j = 0; j < kNy; ++j)
    {
      for (int i = 0; i < columns; ++i)
      {
        slice->SetPixel({{i, j, 0}}, voxelValue(i, j, k));
      }
    }
    auto io = itk::GDCMImageIO::New();
    io->KeepOriginalUIDOn();
    itk::MetaDataDictionary& tags = io->GetMetaDataDictionary();
    itk::EncapsulateMetaData<std::string>(tags, "0008|0060", "CT");
    itk::EncapsulateMetaData<std::string>(tags, "0028|0004", "MONOCHROME2");
    itk::EncapsulateMetaData<std::string>(tags, "0020|000d", "1.2.826.0.1.3680043.2.1125.1.1");
    itk::EncapsulateMetaData<std::string>(tags, "0020|000e", "1.2.826.0.1.3680043.2.1125.1.2");
    itk::EncapsulateMetaData<std::string>(
        tags, "0008|0018", "1.2.826.0.1.3680043.2.1125.1.3." + std::to_string(k + 1));
    itk::EncapsulateMetaData<std::string>(tags, "0020|0013", std::to_string(k + 1));
    auto writer = itk::ImageFileWriter<Slice>::New();
    writer->SetImageIO(io);
    writer->SetInput(slice);
    writer->SetFileName((folder / ("slice" + std::to_string(k) + ".dcm")).string());
    writer->UseInputMetaDataDictionaryOff();
    writer->Update();
  }
}

fs::path scratchFolder(const std::string& name)
{
  const fs::path folder =
      fs::temp_directory_path() / ("tubular-dicom-" + std::to_string(getpid()) + "-" + name);
  fs::remove_all(folder);
  fs::create_directories(folder);
  return folder;
}

std::string refusal(const std::string& path)
{
  vtkNew<vtkMatrix4x4> ijkToRas;
  try
  {
    tubular::readImage(path, ijkToRas);
  }
  catch (const tubular::InvalidInputError& error)
  {
    return error.what();
  }
  return "";
}

} // namespace

TEST(ImageIO, DicomSeriesFolderReadsWithItsValuesAndPlacement)
{
  const fs::path folder = scratchFolder("whole");
  writeSeries(folder);
  vtkNew<vtkMatrix4x4> ijkToRas;
  tubular::ImageFileInfo info;
  vtkSmartPointer<vtkImageData> image = tubular::readImage(folder.string(), ijkToRas, &info);
  EXPECT_EQ(info.format, "DICOM");
  EXPECT_EQ(info.sliceFiles, kNz);
  int dims[3];
  image->GetDimensions(dims);
  ASSERT_EQ(dims[0], kNx);
  ASSERT_EQ(dims[1], kNy);
  ASSERT_EQ(dims[2], kNz);
  // The slices may come in either order along the normal: the voxel values say which, and the
  // origin must then be the position of the slice that came first.
  const bool reversed = image->GetScalarComponentAsDouble(0, 0, 0, 0) != voxelValue(0, 0, 0);
  for (int k = 0; k < kNz; ++k)
  {
    const int source = reversed ? kNz - 1 - k : k;
    for (int j = 0; j < kNy; j += 5)
    {
      for (int i = 0; i < kNx; i += 3)
      {
        ASSERT_EQ(image->GetScalarComponentAsDouble(i, j, k, 0), voxelValue(i, j, source));
      }
    }
  }
  const auto first = slicePosition(reversed ? kNz - 1 : 0, seriesDirection());
  const double p0[4] = {0, 0, 0, 1};
  double origin[4];
  ijkToRas->MultiplyPoint(p0, origin);
  EXPECT_NEAR(origin[0], -first[0], 1e-3);
  EXPECT_NEAR(origin[1], -first[1], 1e-3);
  EXPECT_NEAR(origin[2], first[2], 1e-3);
  // RAS = LPS with x and y negated; spacing and the turned in-plane axes survive; the slice axis
  // points from the first slice to the next.
  const double c = std::cos(M_PI / 6.0), s = std::sin(M_PI / 6.0);
  EXPECT_NEAR(ijkToRas->GetElement(0, 0), -c * kSpacing[0], 1e-4);
  EXPECT_NEAR(ijkToRas->GetElement(1, 0), -s * kSpacing[0], 1e-4);
  EXPECT_NEAR(ijkToRas->GetElement(0, 1), s * kSpacing[1], 1e-4);
  EXPECT_NEAR(ijkToRas->GetElement(1, 1), -c * kSpacing[1], 1e-4);
  EXPECT_NEAR(ijkToRas->GetElement(2, 2), (reversed ? -1.0 : 1.0) * kSpacing[2], 1e-3);
  fs::remove_all(folder);
}

TEST(ImageIO, RefusesAnEmptyFolder)
{
  const fs::path folder = scratchFolder("empty");
  EXPECT_NE(refusal(folder.string()).find("no DICOM series"), std::string::npos)
      << refusal(folder.string());
  fs::remove_all(folder);
}

TEST(ImageIO, RefusesADicomSeriesWithAMissingSlice)
{
  const fs::path folder = scratchFolder("gap");
  writeSeries(folder, {.missingSlice = 3});
  const std::string message = refusal(folder.string());
  EXPECT_NE(message.find("5 mm apart where the others are 2.5 mm"), std::string::npos) << message;
  fs::remove_all(folder);
}

TEST(ImageIO, RefusesTwoDicomSlicesAtOnePosition)
{
  const fs::path folder = scratchFolder("same");
  writeSeries(folder, {.sliceAtPreviousPosition = 2});
  const std::string message = refusal(folder.string());
  EXPECT_NE(message.find("lie at the same position"), std::string::npos) << message;
  fs::remove_all(folder);
}

TEST(ImageIO, RefusesADicomSliceOfAnotherSize)
{
  // The slice of another size makes a series of its own; the one left has a hole.
  const fs::path folder = scratchFolder("size");
  writeSeries(folder, {.smallerSlice = 4});
  const std::string message = refusal(folder.string());
  EXPECT_NE(message.find("5 mm apart where the others are 2.5 mm"), std::string::npos) << message;
  EXPECT_NE(message.find("the folder holds 2 series"), std::string::npos) << message;
  fs::remove_all(folder);
}

TEST(ImageIO, RefusesADicomSliceWhosePixelDataAreShorterThanItsRowsAndColumns)
{
  const fs::path folder = scratchFolder("rows");
  writeSeries(folder);
  const fs::path file = folder / "slice0.dcm";
  std::ifstream in(file, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  // Rows (0028,0010), 2 bytes, implicit VR (4-byte length) as ITK writes it, or explicit VR
  // ("US" and a 2-byte length): claim 4000 rows.
  size_t value = bytes.find(std::string("\x28\x00\x10\x00\x02\x00\x00\x00", 8));
  if (value == std::string::npos)
  {
    value = bytes.find(std::string("\x28\x00\x10\x00US\x02\x00", 8));
  }
  ASSERT_NE(value, std::string::npos);
  value += 8;
  bytes[value] = static_cast<char>(4000 & 0xff);
  bytes[value + 1] = static_cast<char>(4000 >> 8);
  std::ofstream(file, std::ios::binary) << bytes;
  const std::string message = refusal(file.string());
  EXPECT_NE(message.find("the DICOM pixel data are truncated: 4000 x 20 pixels"), std::string::npos)
      << message;
  // In its folder the spoilt slice makes a series of its own: the other five are read, and the
  // description says that the folder held two.
  vtkNew<vtkMatrix4x4> ijkToRas;
  tubular::ImageFileInfo info;
  tubular::readImage(folder.string(), ijkToRas, &info);
  EXPECT_EQ(info.sliceFiles, kNz - 1);
  EXPECT_NE(info.description.find("the largest of 2 series"), std::string::npos)
      << info.description;
  fs::remove_all(folder);
}
