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

#include <cmath>
#include <filesystem>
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

// Writes the volume as one DICOM file per slice: LPS origin (10, -20, 30), a direction turned by
// 30 degrees about the patient's long axis.
void writeSeries(const fs::path& folder)
{
  using Slice = itk::Image<short, 3>;
  const double c = std::cos(M_PI / 6.0), s = std::sin(M_PI / 6.0);
  Slice::DirectionType direction;
  direction.SetIdentity();
  direction(0, 0) = c;
  direction(1, 0) = s;
  direction(0, 1) = -s;
  direction(1, 1) = c;
  for (int k = 0; k < kNz; ++k)
  {
    auto slice = Slice::New();
    Slice::SizeType size = {{kNx, kNy, 1}};
    slice->SetRegions(size);
    slice->Allocate();
    const double spacing[3] = {kSpacing[0], kSpacing[1], kSpacing[2]};
    slice->SetSpacing(spacing);
    slice->SetDirection(direction);
    const double origin[3] = {10.0 + k * kSpacing[2] * direction(0, 2),
                              -20.0 + k * kSpacing[2] * direction(1, 2),
                              30.0 + k * kSpacing[2] * direction(2, 2)};
    slice->SetOrigin(origin);
    for (int j = 0; j < kNy; ++j)
    {
      for (int i = 0; i < kNx; ++i)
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

} // namespace

TEST(ImageIO, DicomSeriesFolderReadsWithItsValuesAndPlacement)
{
  const fs::path folder = fs::temp_directory_path() / ("tubular-dicom-" + std::to_string(getpid()));
  fs::create_directories(folder);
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
  // The slices may come in either order along the normal; the placement says which.
  const double p0[4] = {0, 0, 0, 1};
  double origin[4];
  ijkToRas->MultiplyPoint(p0, origin);
  const bool reversed = std::abs(origin[2] - 30.0) > 1e-3;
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
  // RAS = LPS with x and y negated; spacing and the turned in-plane axes survive.
  const double c = std::cos(M_PI / 6.0), s = std::sin(M_PI / 6.0);
  EXPECT_NEAR(ijkToRas->GetElement(0, 0), -c * kSpacing[0], 1e-4);
  EXPECT_NEAR(ijkToRas->GetElement(1, 0), -s * kSpacing[0], 1e-4);
  EXPECT_NEAR(ijkToRas->GetElement(0, 1), s * kSpacing[1], 1e-4);
  EXPECT_NEAR(ijkToRas->GetElement(1, 1), -c * kSpacing[1], 1e-4);
  EXPECT_NEAR(std::abs(ijkToRas->GetElement(2, 2)), kSpacing[2], 1e-3);
  if (!reversed)
  {
    EXPECT_NEAR(origin[0], -10.0, 1e-3);
    EXPECT_NEAR(origin[1], 20.0, 1e-3);
    EXPECT_NEAR(origin[2], 30.0, 1e-3);
  }
  fs::remove_all(folder);

  // An empty folder is not a series.
  fs::create_directories(folder);
  try
  {
    tubular::readImage(folder.string(), ijkToRas);
    ADD_FAILURE() << "an empty folder was read";
  }
  catch (const tubular::InvalidInputError& error)
  {
    EXPECT_NE(std::string(error.what()).find("no DICOM series"), std::string::npos) << error.what();
  }
  fs::remove_all(folder);
}
