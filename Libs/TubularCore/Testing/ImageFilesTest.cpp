// Image files that ITK would read wrongly (a truncated file as if whole, a header claiming any
// size, a NaN or zero voxel size as 1 mm) are refused with the reason; whole files still read.
#include "Core/Errors.h"
#include "IO/ImageIO.h"
#include "ScratchFiles.h"

#include <vtkImageData.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkShortArray.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <zlib.h>

using namespace tubular;

namespace
{

constexpr int kNx = 12, kNy = 10, kNz = 8;

std::string scratch(const std::string& name)
{
  return test::scratchPath("tubular-images", name);
}

short voxel(int i, int j, int k)
{
  return static_cast<short>(-1000 + 7 * i + 31 * j + 211 * k);
}

std::string voxelBytes()
{
  std::string bytes;
  for (int k = 0; k < kNz; ++k)
  {
    for (int j = 0; j < kNy; ++j)
    {
      for (int i = 0; i < kNx; ++i)
      {
        const short value = voxel(i, j, k);
        bytes.append(reinterpret_cast<const char*>(&value), 2);
      }
    }
  }
  return bytes;
}

std::string gzipped(const std::string& bytes)
{
  z_stream stream{};
  deflateInit2(&stream, Z_DEFAULT_COMPRESSION, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY);
  std::string out(deflateBound(&stream, bytes.size()) + 64, '\0');
  stream.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data()));
  stream.avail_in = static_cast<uInt>(bytes.size());
  stream.next_out = reinterpret_cast<Bytef*>(out.data());
  stream.avail_out = static_cast<uInt>(out.size());
  deflate(&stream, Z_FINISH);
  out.resize(stream.total_out);
  deflateEnd(&stream);
  return out;
}

std::string nrrdHeader(const std::string& sizes = "12 10 8", const std::string& encoding = "raw",
                       const std::string& origin = "(1,2,3)")
{
  return "NRRD0004\ntype: int16\ndimension: 3\nspace: left-posterior-superior\nsizes: " + sizes +
         "\nspace directions: (0.5,0,0) (0,0.5,0) (0,0,2)\nkinds: domain domain domain\n"
         "endian: little\nencoding: " +
         encoding + "\nspace origin: " + origin + "\n\n";
}

// A whole image written by the project's writer (through ITK) in `extension`.
// Writes the test image to `path`.
void writeTestImage(const std::string& path)
{
  vtkNew<vtkImageData> image;
  image->SetDimensions(kNx, kNy, kNz);
  image->AllocateScalars(VTK_SHORT, 1);
  for (int k = 0; k < kNz; ++k)
  {
    for (int j = 0; j < kNy; ++j)
    {
      for (int i = 0; i < kNx; ++i)
      {
        *static_cast<short*>(image->GetScalarPointer(i, j, k)) = voxel(i, j, k);
      }
    }
  }
  vtkNew<vtkMatrix4x4> ijkToRas;
  ijkToRas->SetElement(0, 0, -0.5);
  ijkToRas->SetElement(1, 1, -0.5);
  ijkToRas->SetElement(2, 2, 2.0);
  writeImage(image, ijkToRas, path);
}

std::string writtenImage(const std::string& name)
{
  const std::string path = scratch(name);
  writeTestImage(path);
  return path;
}

std::string refusal(const std::string& path)
{
  return test::refusalOf(
      [&]
      {
        vtkNew<vtkMatrix4x4> ijkToRas;
        readImage(path, ijkToRas);
      });
}

void expectReadsWhole(const std::string& path)
{
  vtkNew<vtkMatrix4x4> ijkToRas;
  vtkSmartPointer<vtkImageData> image = readImage(path, ijkToRas);
  int dims[3];
  image->GetDimensions(dims);
  ASSERT_EQ(dims[0], kNx) << path;
  ASSERT_EQ(dims[1], kNy);
  ASSERT_EQ(dims[2], kNz);
  EXPECT_EQ(image->GetScalarComponentAsDouble(kNx - 1, kNy - 1, kNz - 1, 0),
            voxel(kNx - 1, kNy - 1, kNz - 1))
      << path;
  EXPECT_NEAR(std::abs(ijkToRas->GetElement(2, 2)), 2.0, 1e-9) << path;
}

// Refused with the reason, naming the file, also under a 2 GB address space (a reader that
// believed a damaged header and allocated what it claims would fail there first).
void expectRefused(const std::string& path, const std::string& reason)
{
  const std::string message = test::refusalUnderMemoryLimit(2ull << 30,
                                                            [&]
                                                            {
                                                              vtkNew<vtkMatrix4x4> ijkToRas;
                                                              readImage(path, ijkToRas);
                                                            });
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find(reason), std::string::npos) << message;
}

} // namespace

TEST(ImageFiles, WholeFilesOfEveryFormatRead)
{
  test::writeFileBytes(scratch("whole.nrrd"), nrrdHeader() + voxelBytes());
  test::writeFileBytes(scratch("whole-gzip.nrrd"),
                       nrrdHeader("12 10 8", "gzip") + gzipped(voxelBytes()));
  for (const std::string& path :
       {scratch("whole.nrrd"), scratch("whole-gzip.nrrd"), writtenImage("whole.nii"),
        writtenImage("whole.nii.gz"), writtenImage("whole.mha")})
  {
    expectReadsWhole(path);
  }
}

TEST(ImageFiles, TruncatedDataAreRefusedInEveryFormat)
{
  for (const std::string& name : {"cut.nii", "cut.nii.gz", "cut.mha"})
  {
    const std::string path = writtenImage(name);
    const std::string bytes = test::fileBytes(path);
    test::writeFileBytes(path, bytes.substr(0, bytes.size() * 2 / 3));
    expectRefused(path, "truncated");
  }
  const std::string raw = scratch("cut.nrrd");
  test::writeFileBytes(raw, nrrdHeader() + voxelBytes().substr(0, 900));
  expectRefused(raw, "the NRRD data are truncated: its header announces 12 x 10 x 8 voxels (1920 "
                     "bytes) but 900 bytes are there");
  const std::string gzip = scratch("cut-gzip.nrrd");
  const std::string compressed = gzipped(voxelBytes());
  test::writeFileBytes(gzip,
                       nrrdHeader("12 10 8", "gzip") + compressed.substr(0, compressed.size() / 2));
  expectRefused(gzip, "truncated");
}

TEST(ImageFiles, HeadersClaimingHugeImagesAreRefusedAtOnce)
{
  const std::string nrrd = scratch("claims.nrrd");
  test::writeFileBytes(nrrd, nrrdHeader("1500 1500 1500") + std::string(64, '\0'));
  expectRefused(nrrd, "1500 x 1500 x 1500 voxels");
  const std::string gzip = scratch("claims-gzip.nrrd");
  test::writeFileBytes(gzip,
                       nrrdHeader("1500 1500 1500", "gzip") + gzipped(std::string(4096, '\0')));
  expectRefused(gzip, "cannot hold that much");
  // A NIfTI header claiming 1000 x 1000 x 1000 voxels, and nothing after it.
  const std::string nifti = writtenImage("claims.nii");
  std::string header = test::fileBytes(nifti).substr(0, 352);
  const std::int16_t thousand = 1000;
  for (int k = 1; k <= 3; ++k)
  {
    std::memcpy(header.data() + 40 + 2 * k, &thousand, 2);
  }
  test::writeFileBytes(nifti, header);
  expectRefused(nifti, "1000 x 1000 x 1000 voxels");
}

TEST(ImageFiles, MalformedNrrdFieldsAreRefusedByName)
{
  const std::pair<std::string, std::string> cases[] = {
      {nrrdHeader("abc"), "the NRRD sizes 'abc' are not positive integers"},
      {nrrdHeader("0 -128 -1"), "the NRRD sizes '0 -128 -1' are not positive integers"},
      {nrrdHeader("12 10"), "do not give 3 sizes"},
      {nrrdHeader("12 10 8", "raw", ""), "the NRRD space origin is empty"},
      {nrrdHeader("12 10 8", "raw", "(1,nan,3"), "space origin"},
  };
  int index = 0;
  for (const auto& [header, reason] : cases)
  {
    const std::string path = scratch("field" + std::to_string(index++) + ".nrrd");
    test::writeFileBytes(path, header + voxelBytes());
    expectRefused(path, reason);
  }
}

TEST(ImageFiles, NiftiVoxelSizesThatAreNotNumbersAreRefused)
{
  for (const float spacing : {std::nanf(""), 0.0f})
  {
    const std::string path = writtenImage("spacing.nii");
    std::string bytes = test::fileBytes(path);
    std::memcpy(bytes.data() + 80, &spacing, 4); // pixdim[1]
    test::writeFileBytes(path, bytes);
    expectRefused(path, "the NIfTI voxel size of axis 1 is");
  }
}

TEST(ImageFiles, NiftiAndMetaImageVoxelSizesFarOutsideAnyScanAreRefused)
{
  for (const float spacing : {-1e30f, 3e5f, 2e-6f})
  {
    const std::string path = writtenImage("implausible.nii");
    std::string bytes = test::fileBytes(path);
    std::memcpy(bytes.data() + 84, &spacing, 4); // pixdim[2]
    test::writeFileBytes(path, bytes);
    expectRefused(path, "the NIfTI voxel size of axis 2 is");
    expectRefused(path, "a voxel size is a number from 0.0001 to 10000 mm");
  }
  const std::string meta = scratch("implausible.mha");
  test::writeFileBytes(meta, "ObjectType = Image\nNDims = 3\nDimSize = 12 10 8\n"
                             "ElementSpacing = 0.5 1e30 2\nElementType = MET_SHORT\n"
                             "ElementDataFile = LOCAL\n" +
                                 voxelBytes());
  expectRefused(meta, "the MetaImage ElementSpacing '0.5 1e30 2' are implausible");
  const std::string nrrd = scratch("implausible.nrrd");
  std::string header = nrrdHeader();
  header.replace(header.find("(0,0,2)"), 7, "(0,0,-2e12)");
  test::writeFileBytes(nrrd, header + voxelBytes());
  expectRefused(nrrd, "give a voxel size of");
}

// A gzip stream whose bytes were damaged still decodes, often to data of the right length;
// only its checksum, at the end, tells. Each damaged file is refused as damaged, and a whole
// file of two gzip members (as concatenating tools write) still reads.
TEST(ImageFiles, DamagedGzipStreamsAreFoundByTheirChecksum)
{
  const std::string good = gzipped(voxelBytes());
  const auto checksumDamaged = [](std::string bytes)
  {
    bytes[bytes.size() - 6] ^= 0x21; // inside the CRC-32 of the trailer
    return bytes;
  };
  const auto middleDamaged = [](std::string bytes)
  {
    for (size_t k = bytes.size() / 3; k < bytes.size() / 3 + 40; k += 7)
    {
      bytes[k] ^= 0x5a;
    }
    return bytes;
  };
  const std::string nrrd = scratch("damaged-gzip.nrrd");
  test::writeFileBytes(nrrd, nrrdHeader("12 10 8", "gzip") + checksumDamaged(good));
  expectRefused(nrrd, "the compressed data are damaged");
  test::writeFileBytes(nrrd, nrrdHeader("12 10 8", "gzip") + middleDamaged(good));
  expectRefused(nrrd, "the compressed data are damaged");
  const std::string nifti = writtenImage("damaged.nii.gz");
  const std::string whole = test::fileBytes(nifti);
  test::writeFileBytes(nifti, checksumDamaged(whole));
  expectRefused(nifti, "the compressed data are damaged (incorrect data check");
  test::writeFileBytes(nifti, middleDamaged(whole));
  expectRefused(nifti, "the compressed data are damaged");
  // Cut just before the 8-byte trailer: every voxel is there, the checksum is not.
  test::writeFileBytes(nrrd, nrrdHeader("12 10 8", "gzip") + good.substr(0, good.size() - 8));
  expectRefused(nrrd, "end before their checksum");
  const std::string bytes = voxelBytes();
  const std::string twoMembers = gzipped(bytes.substr(0, 1000)) + gzipped(bytes.substr(1000));
  test::writeFileBytes(nrrd, nrrdHeader("12 10 8", "gzip") + twoMembers);
  expectReadsWhole(nrrd);
}

TEST(ImageFiles, AMetaImageHeaderWithoutItsDataSaysSo)
{
  const std::string header = scratch("split.mhd");
  const std::string data = scratch("split.raw");
  test::writeFileBytes(header, "ObjectType = Image\nNDims = 3\nDimSize = 12 10 8\n"
                               "ElementSpacing = 0.5 0.5 2\nElementType = MET_SHORT\n"
                               "ElementDataFile = " +
                                   data.substr(data.find_last_of('/') + 1) + "\n");
  test::writeFileBytes(data, voxelBytes());
  expectReadsWhole(header);
  test::writeFileBytes(data, voxelBytes().substr(0, 100));
  expectRefused(header, "data are truncated");
  std::remove(data.c_str());
  expectRefused(header, "its data file '" + data + "' (ElementDataFile) is missing");
}

TEST(ImageFiles, AnImageWriterThatFailsHalfWayKeepsThePreviousFile)
{
  for (const std::string name : {"halfway.nii.gz", "halfway.nii", "halfway.mha", "halfway.nrrd"})
  {
    const std::string path = writtenImage(name);
    const std::string before = test::fileBytes(path);
    // ITK's writers may not say why they fail; the file's check after writing catches them.
    // The same path in the child (whose process id, and so whose scratch names, differ).
    const test::LimitedWrite outcome =
        test::writeUnderSizeLimit(512, [&] { writeTestImage(path); });
    EXPECT_TRUE(outcome == test::LimitedWrite::FailedWithCause ||
                outcome == test::LimitedWrite::FailedWithoutCause)
        << name << " was written or crashed under the size limit";
    EXPECT_TRUE(test::fileBytes(path) == before) << name << ": the previous file was replaced";
  }
}
