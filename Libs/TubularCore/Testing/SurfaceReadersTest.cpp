// The checked surface readers (legacy VTK, PLY, and the structure check before VTK's XML
// reader) against files written by VTK's own writers, and against damaged copies of them.
#include "Core/Errors.h"
#include "IO/MeshIO.h"
#include "ScratchFiles.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPLYWriter.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataWriter.h>
#include <vtkSmartPointer.h>
#include <vtkSphereSource.h>
#include <vtkStringArray.h>
#include <vtkUnsignedCharArray.h>
#include <vtkXMLPolyDataWriter.h>

#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <sstream>
#include <unistd.h>

using namespace tubular;

namespace
{

std::string scratch(const std::string& name)
{
  return test::scratchPath("tubular-readers", name);
}

using test::fileBytes;
using test::writeFileBytes;

// A sphere in RAS with arrays of several types on points, cells and the dataset, the way a
// parameterized model carries them.
vtkSmartPointer<vtkPolyData> decoratedSphere()
{
  vtkNew<vtkSphereSource> sphere;
  sphere->SetThetaResolution(9);
  sphere->SetPhiResolution(7);
  sphere->Update();
  auto surface = vtkSmartPointer<vtkPolyData>::New();
  surface->DeepCopy(sphere->GetOutput());
  vtkNew<vtkDoubleArray> coordinates;
  coordinates->SetName("CylindricalCoordinates");
  coordinates->SetNumberOfComponents(2);
  coordinates->SetComponentName(0, "angle");
  coordinates->SetNumberOfTuples(surface->GetNumberOfPoints());
  vtkNew<vtkIntArray> ids;
  ids->SetName("InputVertexId");
  ids->SetNumberOfTuples(surface->GetNumberOfPoints());
  for (vtkIdType i = 0; i < surface->GetNumberOfPoints(); ++i)
  {
    coordinates->SetTuple2(i, 0.1 * static_cast<double>(i), 1.0 / (1.0 + static_cast<double>(i)));
    ids->SetValue(i, static_cast<int>(3 * i + 1));
  }
  surface->GetPointData()->AddArray(coordinates);
  surface->GetPointData()->AddArray(ids);
  vtkNew<vtkFloatArray> area;
  area->SetName("DistortionArea");
  area->SetNumberOfTuples(surface->GetNumberOfPolys());
  for (vtkIdType c = 0; c < surface->GetNumberOfPolys(); ++c)
  {
    area->SetValue(c, 1.0f + 0.25f * static_cast<float>(c));
  }
  surface->GetCellData()->AddArray(area);
  vtkNew<vtkDoubleArray> length;
  length->SetName("CylinderLength");
  length->InsertNextValue(23.8125);
  vtkNew<vtkStringArray> method;
  method->SetName("ParameterizationMethod");
  method->InsertNextValue("stretch map");
  surface->GetFieldData()->AddArray(length);
  surface->GetFieldData()->AddArray(method);
  return surface;
}

using Writer = std::function<void(vtkPolyData*, const std::string&)>;

struct WriterCase
{
  std::string name;
  std::string extension;
  Writer write;
  bool keepsArrays;
  /// What the file says it is: the writer's SPACE tag, or LPS, Slicer's default, without one.
  CoordinateSystem space;
};

std::vector<WriterCase> writerCases()
{
  std::vector<WriterCase> cases;
  for (int version : {42, 51})
  {
    for (bool binary : {false, true})
    {
      cases.push_back({"vtk" + std::to_string(version) + (binary ? "binary" : "ascii"), ".vtk",
                       [version, binary](vtkPolyData* data, const std::string& path)
                       {
                         vtkNew<vtkPolyDataWriter> writer;
                         writer->SetInputData(data);
                         writer->SetFileName(path.c_str());
                         writer->SetHeader("exported SPACE=RAS");
                         if (version == 42)
                         {
                           writer->SetFileVersion(vtkDataWriter::VTK_LEGACY_READER_VERSION_4_2);
                         }
                         if (binary)
                         {
                           writer->SetFileTypeToBinary();
                         }
                         ASSERT_TRUE(writer->Write());
                       },
                       true, CoordinateSystem::RAS});
    }
  }
  const std::pair<const char*, int> modes[] = {
      {"ascii", 0}, {"inline", 1}, {"raw", 2}, {"base64", 3}};
  for (const auto& [mode, m] : modes)
  {
    for (int compressor : {0, 1, 2})
    {
      cases.push_back({std::string("vtp") + mode + std::to_string(compressor), ".vtp",
                       [m = m, compressor](vtkPolyData* data, const std::string& path)
                       {
                         vtkNew<vtkXMLPolyDataWriter> writer;
                         writer->SetInputData(data);
                         writer->SetFileName(path.c_str());
                         if (m == 0)
                         {
                           writer->SetDataModeToAscii();
                         }
                         else if (m == 1)
                         {
                           writer->SetDataModeToBinary();
                         }
                         else
                         {
                           writer->SetDataModeToAppended();
                           writer->SetEncodeAppendedData(m == 3);
                         }
                         if (compressor == 0)
                         {
                           writer->SetCompressorTypeToNone();
                         }
                         else if (compressor == 1)
                         {
                           writer->SetCompressorTypeToZLib();
                         }
                         else
                         {
                           writer->SetCompressorTypeToLZ4();
                         }
                         ASSERT_TRUE(writer->Write());
                       },
                       true, CoordinateSystem::LPS});
    }
  }
  for (bool binary : {false, true})
  {
    cases.push_back({std::string("ply") + (binary ? "binary" : "ascii"), ".ply",
                     [binary](vtkPolyData* data, const std::string& path)
                     {
                       vtkNew<vtkPLYWriter> writer;
                       writer->SetInputData(data);
                       writer->SetFileName(path.c_str());
                       writer->AddComment("SPACE=RAS");
                       if (binary)
                       {
                         writer->SetFileTypeToBinary();
                       }
                       else
                       {
                         writer->SetFileTypeToASCII();
                       }
                       ASSERT_TRUE(writer->Write());
                     },
                     false, CoordinateSystem::RAS});
  }
  return cases;
}

std::string refusal(const std::string& path)
{
  return test::refusalOf([&] { readSurface(path); });
}

void PrintTo(const WriterCase& writerCase, std::ostream* out)
{
  *out << writerCase.name;
}

} // namespace

class SurfaceReaders : public ::testing::TestWithParam<WriterCase>
{
};

TEST_P(SurfaceReaders, ReadWhatVtksOwnWriterWrote)
{
  const WriterCase& writerCase = GetParam();
  vtkSmartPointer<vtkPolyData> original = decoratedSphere();
  const std::string path = scratch(writerCase.name + writerCase.extension);
  writerCase.write(original, path);
  // VTK's XML writer writes no SPACE tag, so the reader assumes LPS and flips x and y; the
  // others say RAS, and nothing is flipped.
  SurfaceFileInfo info;
  vtkSmartPointer<vtkPolyData> read = readSurface(path, &info);
  EXPECT_EQ(info.space, writerCase.space);
  const double sign = writerCase.space == CoordinateSystem::RAS ? 1.0 : -1.0;
  EXPECT_EQ(info.spaceTagFound, writerCase.extension != ".vtp");
  ASSERT_EQ(read->GetNumberOfPoints(), original->GetNumberOfPoints());
  ASSERT_EQ(read->GetNumberOfPolys(), original->GetNumberOfPolys());
  const double tolerance =
      writerCase.extension == ".vtk" && writerCase.name.find("ascii") != std::string::npos ? 1e-5
                                                                                           : 1e-7;
  for (vtkIdType i = 0; i < original->GetNumberOfPoints(); ++i)
  {
    double a[3], b[3];
    original->GetPoint(i, a);
    read->GetPoint(i, b);
    EXPECT_NEAR(b[0], sign * a[0], tolerance);
    EXPECT_NEAR(b[1], sign * a[1], tolerance);
    EXPECT_NEAR(b[2], a[2], tolerance);
  }
  vtkCellArray* originalPolys = original->GetPolys();
  vtkCellArray* readPolys = read->GetPolys();
  for (vtkIdType c = 0; c < original->GetNumberOfPolys(); ++c)
  {
    vtkNew<vtkIdList> a, b;
    originalPolys->GetCellAtId(c, a);
    readPolys->GetCellAtId(c, b);
    ASSERT_EQ(a->GetNumberOfIds(), b->GetNumberOfIds());
    for (vtkIdType k = 0; k < a->GetNumberOfIds(); ++k)
    {
      EXPECT_EQ(a->GetId(k), b->GetId(k)) << "cell " << c;
    }
  }
  if (!writerCase.keepsArrays)
  {
    return;
  }
  auto* coordinates = read->GetPointData()->GetArray("CylindricalCoordinates");
  auto* ids = read->GetPointData()->GetArray("InputVertexId");
  auto* area = read->GetCellData()->GetArray("DistortionArea");
  ASSERT_NE(coordinates, nullptr);
  ASSERT_NE(ids, nullptr);
  ASSERT_NE(area, nullptr);
  ASSERT_EQ(coordinates->GetNumberOfComponents(), 2);
  for (vtkIdType i = 0; i < original->GetNumberOfPoints(); ++i)
  {
    EXPECT_NEAR(coordinates->GetComponent(i, 0), 0.1 * static_cast<double>(i), 1e-6);
    EXPECT_NEAR(coordinates->GetComponent(i, 1), 1.0 / (1.0 + static_cast<double>(i)), 1e-6);
    EXPECT_EQ(ids->GetComponent(i, 0), 3.0 * static_cast<double>(i) + 1.0);
  }
  for (vtkIdType c = 0; c < original->GetNumberOfPolys(); ++c)
  {
    EXPECT_NEAR(area->GetComponent(c, 0), 1.0 + 0.25 * static_cast<double>(c), 1e-5);
  }
  auto* length = read->GetFieldData()->GetArray("CylinderLength");
  auto* method = vtkStringArray::SafeDownCast(
      read->GetFieldData()->GetAbstractArray("ParameterizationMethod"));
  ASSERT_NE(length, nullptr);
  ASSERT_NE(method, nullptr);
  EXPECT_EQ(length->GetComponent(0, 0), 23.8125);
  EXPECT_EQ(method->GetValue(0), "stretch map");
}

TEST_P(SurfaceReaders, RefuseEveryTruncationWithAReason)
{
  const WriterCase& writerCase = GetParam();
  const std::string path = scratch("whole-" + writerCase.name + writerCase.extension);
  writerCase.write(decoratedSphere(), path);
  const std::string bytes = fileBytes(path);
  const std::string cut = scratch("cut-" + writerCase.name + writerCase.extension);
  int refused = 0, tried = 0;
  for (size_t length = 1; length + 1 < bytes.size();
       length += std::max<size_t>(1, bytes.size() / 97))
  {
    writeFileBytes(cut, bytes.substr(0, length));
    ++tried;
    try
    {
      readSurface(cut);
    }
    catch (const InvalidInputError& error)
    {
      ++refused;
      EXPECT_NE(std::string(error.what()).find(cut), std::string::npos) << error.what();
    }
  }
  // An ASCII file cut inside its last number still parses (one digit shorter); every other cut
  // is refused.
  EXPECT_GE(refused, tried - 2) << writerCase.name;
}

INSTANTIATE_TEST_SUITE_P(VtkWriters, SurfaceReaders, ::testing::ValuesIn(writerCases()),
                         [](const auto& info) { return info.param.name; });

TEST(SurfaceReaders, RefuseHeadersClaimingBillionsOfElementsAtOnce)
{
  const std::string plyPath = scratch("claims.ply");
  writeFileBytes(plyPath, "ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\n"
                          "property float x\nproperty float y\nproperty float z\nelement face 1\n"
                          "property list uchar int vertex_indices\nend_header\n" +
                              std::string(100, '\0'));
  const std::string vtkPath = scratch("claims.vtk");
  writeFileBytes(vtkPath, "# vtk DataFile Version 4.2\nclaims\nBINARY\nDATASET POLYDATA\n"
                          "POINTS 2000000000 float\n" +
                              std::string(100, '\0'));
  const std::string asciiPath = scratch("claims-ascii.vtk");
  writeFileBytes(asciiPath,
                 "# vtk DataFile Version 4.2\nclaims\nASCII\nDATASET POLYDATA\n"
                 "POINTS 3 float\n0 0 0 1 0 0 0 1 0\nPOLYGONS 1000000000 4000000000\n3 0 1 2\n");
  for (const std::string& path : {plyPath, vtkPath, asciiPath})
  {
    // Refused from the header, not after trying to allocate or read gigabytes: under a 2 GB
    // address space (the claims need 24 GB and more), the refusal is the same.
    const std::string message =
        test::refusalUnderMemoryLimit(2ull << 30, [&] { readSurface(path); });
    EXPECT_NE(message.find("truncated"), std::string::npos) << message;
    EXPECT_NE(message.find(path), std::string::npos) << message;
  }
}

TEST(SurfaceReaders, RefuseCellsThatReferToMissingPoints)
{
  const std::string plyPath = scratch("index.ply");
  writeFileBytes(plyPath,
                 "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                 "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                 "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 99999999\n");
  EXPECT_NE(refusal(plyPath).find("refers to vertex 99999999 of 3"), std::string::npos)
      << refusal(plyPath);
  const std::string vtkPath = scratch("index.vtk");
  writeFileBytes(vtkPath, "# vtk DataFile Version 4.2\nx\nASCII\nDATASET POLYDATA\nPOINTS 3 float\n"
                          "0 0 0 1 0 0 0 1 0\nPOLYGONS 1 4\n3 0 1 7\n");
  EXPECT_NE(refusal(vtkPath).find("refer to point 7 of 3"), std::string::npos) << refusal(vtkPath);
  const std::string offsetsPath = scratch("offsets.vtk");
  writeFileBytes(offsetsPath,
                 "# vtk DataFile Version 5.1\nx\nASCII\nDATASET POLYDATA\nPOINTS 3 float\n"
                 "0 0 0 1 0 0 0 1 0\nPOLYGONS 2 3\nOFFSETS vtktypeint64\n0 9\n"
                 "CONNECTIVITY vtktypeint64\n0 1 2\n");
  EXPECT_NE(refusal(offsetsPath).find("offset"), std::string::npos) << refusal(offsetsPath);
}

TEST(SurfaceReaders, RefuseXmlArraysWhoseHeaderDisagreesWithTheCounts)
{
  const std::string path = scratch("counts.vtp");
  vtkNew<vtkXMLPolyDataWriter> writer;
  writer->SetInputData(decoratedSphere());
  writer->SetFileName(path.c_str());
  writer->SetDataModeToAppended();
  writer->SetCompressorTypeToZLib();
  ASSERT_TRUE(writer->Write());
  std::string bytes = fileBytes(path);
  const std::string from =
      "NumberOfPoints=\"" + std::to_string(decoratedSphere()->GetNumberOfPoints()) + "\"";
  const size_t at = bytes.find(from);
  ASSERT_NE(at, std::string::npos);
  bytes.replace(at, from.size(), "NumberOfPoints=\"2000000000\"");
  writeFileBytes(path, bytes);
  const std::string message = refusal(path);
  EXPECT_NE(message.find("the counts of the file disagree"), std::string::npos) << message;
}
