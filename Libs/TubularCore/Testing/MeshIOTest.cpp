#include "IO/MeshIO.h"
#include "Core/Errors.h"
#include "IO/MeshConversion.h"
#include "Phantoms/TubePhantoms.h"
#include "ScratchFiles.h"

#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

using namespace tubular;
namespace fs = std::filesystem;

namespace
{

std::string scratch(const std::string& name)
{
  return test::scratchPath("tubular-io", name);
}

std::string readText(const std::string& path)
{
  return test::fileBytes(path);
}

void writeText(const std::string& path, const std::string& text)
{
  test::writeFileBytes(path, text);
}

std::string refusal(const std::string& path)
{
  return test::refusalOf([&] { readSurface(path); });
}

} // namespace

class MeshIORoundTrip : public ::testing::TestWithParam<std::string>
{
};

TEST_P(MeshIORoundTrip, KeepsGeometryAndConnectivityInRas)
{
  const TriangleMesh mesh = phantoms::curvedVessel(3.0, 30.0, 16, 20);
  const std::string path = scratch("roundtrip" + GetParam());
  writeSurface(toPolyData(mesh), path);
  SurfaceFileInfo info;
  const TriangleMesh back = toTriangleMesh(readSurface(path, &info));
  EXPECT_TRUE(info.spaceTagFound);
  EXPECT_EQ(info.space, CoordinateSystem::LPS);
  ASSERT_EQ(back.vertexCount(), mesh.vertexCount());
  ASSERT_EQ(back.faceCount(), mesh.faceCount());
  // STL and PLY store single precision; STL numbers vertices by first appearance: compare the
  // faces. corner positions.
  const double tolerance = GetParam() == ".stl" || GetParam() == ".ply" ? 1e-5 : 1e-12;
  double worst = 0.0;
  for (int f = 0; f < mesh.faceCount(); ++f)
  {
    for (int k = 0; k < 3; ++k)
    {
      worst = std::max(worst,
                       (back.V.row(back.F(f, k)) - mesh.V.row(mesh.F(f, k))).cwiseAbs().maxCoeff());
    }
  }
  EXPECT_LT(worst, tolerance);
  std::remove(path.c_str());
}

INSTANTIATE_TEST_SUITE_P(EveryFormat, MeshIORoundTrip,
                         ::testing::Values(".vtk", ".vtp", ".stl", ".ply", ".obj"));

TEST(MeshIO, WritesLpsWithTheSlicerSpaceTag)
{
  TriangleMesh triangle;
  triangle.V.resize(3, 3);
  triangle.V << 1, 2, 3, 4, 5, 6, 7, 8, 10;
  triangle.F.resize(1, 3);
  triangle.F << 0, 1, 2;
  const std::string path = scratch("tag.obj");
  writeSurface(toPolyData(triangle), path);
  const std::string text = readText(path);
  EXPECT_NE(text.find("# 3D Slicer output. SPACE=LPS"), std::string::npos);
  // RAS (1, 2, 3) is LPS (-1, -2, 3).
  EXPECT_NE(text.find("v -1 -2 3"), std::string::npos);
  const std::string vtk = scratch("tag.vtk");
  writeSurface(toPolyData(triangle), vtk);
  EXPECT_NE(readText(vtk).find("3D Slicer output. SPACE=LPS"), std::string::npos);
  std::remove(path.c_str());
  std::remove(vtk.c_str());
}

TEST(MeshIO, HonoursRasTagAndAssumesLpsWithoutOne)
{
  const std::string ras = scratch("ras.obj");
  writeText(ras, "# SPACE=RAS\nv 1 2 3\nv 4 5 6\nv 7 8 10\nf 1 2 3\n");
  SurfaceFileInfo info;
  const TriangleMesh a = toTriangleMesh(readSurface(ras, &info));
  EXPECT_EQ(info.space, CoordinateSystem::RAS);
  EXPECT_DOUBLE_EQ(a.V(0, 0), 1.0);
  EXPECT_DOUBLE_EQ(a.V(0, 1), 2.0);
  const std::string untagged = scratch("untagged.obj");
  writeText(untagged, "v 1 2 3\nv 4 5 6\nv 7 8 10\nf 1 2 3\n");
  const TriangleMesh b = toTriangleMesh(readSurface(untagged, &info));
  EXPECT_FALSE(info.spaceTagFound);
  EXPECT_EQ(info.space, CoordinateSystem::LPS);
  EXPECT_DOUBLE_EQ(b.V(0, 0), -1.0);
  EXPECT_DOUBLE_EQ(b.V(0, 1), -2.0);
  EXPECT_DOUBLE_EQ(b.V(0, 2), 3.0);
  std::remove(ras.c_str());
  std::remove(untagged.c_str());
}

TEST(MeshIO, WritesRasWhenAsked)
{
  const TriangleMesh mesh = phantoms::openCylinder(1.0, 2.0, 8, 3);
  const std::string path = scratch("ras.vtp");
  writeSurface(toPolyData(mesh), path, CoordinateSystem::RAS);
  SurfaceFileInfo info;
  const TriangleMesh back = toTriangleMesh(readSurface(path, &info));
  EXPECT_EQ(info.space, CoordinateSystem::RAS);
  EXPECT_LT((back.V - mesh.V).cwiseAbs().maxCoeff(), 1e-12);
  std::remove(path.c_str());
}

TEST(MeshIO, MergesDuplicatedStlVertices)
{
  const TriangleMesh mesh = phantoms::openCylinder(1.0, 2.0, 12, 4);
  const std::string path = scratch("merge.stl");
  writeSurface(toPolyData(mesh), path);
  SurfaceFileInfo info;
  const TriangleMesh back = toTriangleMesh(readSurface(path, &info));
  EXPECT_EQ(back.vertexCount(), mesh.vertexCount());
  EXPECT_EQ(info.mergedVertexCount, 3 * mesh.faceCount() - mesh.vertexCount());
  std::remove(path.c_str());
}

TEST(MeshIO, ReadsAsciiStl)
{
  const std::string path = scratch("ascii.stl");
  writeText(path, "solid test\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
                  "vertex 0 1 0\nendloop\nendfacet\nfacet normal 0 0 1\nouter loop\nvertex 1 0 0\n"
                  "vertex 1 1 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid test\n");
  const TriangleMesh mesh = toTriangleMesh(readSurface(path));
  EXPECT_EQ(mesh.vertexCount(), 4);
  EXPECT_EQ(mesh.faceCount(), 2);
  std::remove(path.c_str());
}

TEST(MeshIO, RefusesBadFilesWithClearMessages)
{
  const std::string stl = scratch("truncated.stl");
  writeSurface(toPolyData(phantoms::openCylinder(1.0, 2.0, 12, 4)), stl);
  const std::string bytes = readText(stl);
  writeText(stl, bytes.substr(0, bytes.size() - 70));
  EXPECT_NE(refusal(stl).find("truncated"), std::string::npos);
  EXPECT_NE(refusal(stl).find(stl), std::string::npos);

  const std::string empty = scratch("empty.vtp");
  writeText(empty, "");
  EXPECT_NE(refusal(empty).find("empty"), std::string::npos);

  EXPECT_NE(refusal(scratch("mesh.xyz")).find("unknown surface file extension '.xyz'"),
            std::string::npos);
  EXPECT_NE(refusal(scratch("missing.vtk")).find("no such file"), std::string::npos);

  const std::string garbage = scratch("garbage.vtk");
  writeText(garbage, "this is not a VTK file\n");
  EXPECT_FALSE(refusal(garbage).empty());

  const std::string noTriangles = scratch("points.obj");
  writeText(noTriangles, "v 0 0 0\nv 1 0 0\n");
  EXPECT_NE(refusal(noTriangles).find("no triangles"), std::string::npos);
  for (const auto& path : {stl, empty, garbage, noTriangles})
  {
    std::remove(path.c_str());
  }
}

TEST(MeshIO, FailedWriteLeavesNoFile)
{
  const TriangleMesh mesh = phantoms::openCylinder(1.0, 2.0, 8, 3);
  const std::string path = "/nonexistent-folder/out.vtp";
  EXPECT_THROW(writeSurface(toPolyData(mesh), path), InvalidInputError);
  EXPECT_THROW(writeSurface(toPolyData(mesh), scratch("out.unknown")), InvalidInputError);
  std::ifstream probe(scratch("out.unknown"));
  EXPECT_FALSE(probe.good());
}

// A write that fails half-way, once its temporary file exists (the file size limit cuts it
// short): for every format the previous file survives, nothing is left beside it, and the
// message gives the cause.
TEST(MeshIO, AWriteThatFailsHalfWayKeepsThePreviousFileAndLeavesNothingElse)
{
  const TriangleMesh big = phantoms::openCylinder(1.0, 2.0, 400, 400);
  for (const std::string extension : {".vtp", ".vtk", ".stl", ".ply", ".obj"})
  {
    const std::string folder = scratch("halfway" + extension.substr(1));
    fs::remove_all(folder);
    fs::create_directories(folder);
    const std::string path = folder + "/surface" + extension;
    writeSurface(toPolyData(phantoms::openCylinder(1.0, 2.0, 8, 3)), path);
    const std::string before = readText(path);
    EXPECT_EQ(test::writeUnderSizeLimit(16384, [&] { writeSurface(toPolyData(big), path); }),
              test::LimitedWrite::FailedWithCause)
        << extension;
    EXPECT_TRUE(readText(path) == before) << extension << ": the previous file was replaced";
    EXPECT_EQ(test::folderEntries(folder), std::vector<std::string>{"surface" + extension})
        << "a temporary file was left";
    fs::remove_all(folder);
  }
}

TEST(MeshIO, KeepsPointAndFieldArraysInVtp)
{
  vtkSmartPointer<vtkPolyData> surface = toPolyData(phantoms::openCylinder(1.0, 2.0, 8, 3));
  vtkNew<vtkDoubleArray> values;
  values->SetName("Values");
  values->SetNumberOfValues(surface->GetNumberOfPoints());
  for (vtkIdType i = 0; i < surface->GetNumberOfPoints(); ++i)
  {
    values->SetValue(i, 0.5 * i);
  }
  surface->GetPointData()->AddArray(values);
  vtkNew<vtkDoubleArray> length;
  length->SetName("Length");
  length->InsertNextValue(42.0);
  surface->GetFieldData()->AddArray(length);
  const std::string path = scratch("arrays.vtp");
  writeSurface(surface, path);
  vtkSmartPointer<vtkPolyData> back = readSurface(path);
  auto* readValues = vtkDoubleArray::SafeDownCast(back->GetPointData()->GetArray("Values"));
  ASSERT_NE(readValues, nullptr);
  EXPECT_DOUBLE_EQ(readValues->GetValue(5), 2.5);
  auto* readLength = vtkDoubleArray::SafeDownCast(back->GetFieldData()->GetArray("Length"));
  ASSERT_NE(readLength, nullptr);
  EXPECT_DOUBLE_EQ(readLength->GetValue(0), 42.0);
  std::remove(path.c_str());
}
