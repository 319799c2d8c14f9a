// Figures judged from their pixels: a binary map gets a legend of its two colours, not a colour
// scale; a flat view with axes keeps its rectangle inside margins and frames it.

#include "IO/MeshConversion.h"
#include "Mesh/MeshGeometry.h"
#include "Parameterization/CylindricalMap.h"
#include "Phantoms/TubePhantoms.h"
#include "Rendering/DissectionRenderer.h"
#include "Rendering/SurfaceRenderer.h"
#include "Scene/FlatModel.h"
#include "Unfolding/Centreline.h"
#include "Unfolding/FlatMesh.h"
#include "Unfolding/ShadingNormals.h"

#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <unistd.h>

using namespace tubular;

namespace
{

struct Picture
{
  int width = 0, height = 0;
  vtkSmartPointer<vtkImageData> image;
  // Row 0 is the top of the picture.
  const unsigned char* at(int x, int y) const
  {
    return static_cast<const unsigned char*>(image->GetScalarPointer(x, height - 1 - y, 0));
  }
  int count(const std::function<bool(const unsigned char*)>& test, int x0 = 0, int y0 = 0,
            int x1 = -1, int y1 = -1) const
  {
    int n = 0;
    for (int y = y0; y < (y1 < 0 ? height : y1); ++y)
    {
      for (int x = x0; x < (x1 < 0 ? width : x1); ++x)
      {
        n += test(at(x, y)) ? 1 : 0;
      }
    }
    return n;
  }
};

Picture readPicture(const std::string& path)
{
  vtkNew<vtkPNGReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  Picture p;
  p.image = reader->GetOutput();
  int dims[3];
  p.image->GetDimensions(dims);
  p.width = dims[0];
  p.height = dims[1];
  if (!std::getenv("TUBULAR_KEEP_FIGURES"))
  {
    std::remove(path.c_str());
  }
  return p;
}

std::string temporaryPng(const std::string& name)
{
  return ::testing::TempDir() + "tubular-figure-" + std::to_string(::getpid()) + "-" + name +
         ".png";
}

bool near(const unsigned char* p, int r, int g, int b, int tolerance = 3)
{
  return std::abs(p[0] - r) <= tolerance && std::abs(p[1] - g) <= tolerance &&
         std::abs(p[2] - b) <= tolerance;
}

// A colour only a blue-to-red colour scale has: a saturated green.
bool rainbowGreen(const unsigned char* p)
{
  return p[1] > 170 && p[0] < 110 && p[2] < 110;
}

// A cylinder of radius 5 mm and length 40 mm with the cell array "Significant": 1 above z = 25.
vtkSmartPointer<vtkPolyData> halfSignificantCylinder(TriangleMesh& mesh, CylindricalMap& map)
{
  mesh = phantoms::openCylinder(5.0, 40.0, 48, 40);
  map.uv.resize(mesh.vertexCount(), 2);
  for (int v = 0; v < mesh.vertexCount(); ++v)
  {
    map.uv(v, 0) = wrapAngle(std::atan2(mesh.V(v, 1), mesh.V(v, 0)));
    map.uv(v, 1) = mesh.V(v, 2) / 5.0;
  }
  map.length = 8.0;
  vtkSmartPointer<vtkPolyData> poly = toPolyData(mesh);
  vtkNew<vtkDoubleArray> significant;
  significant->SetName("Significant");
  significant->SetNumberOfTuples(mesh.faceCount());
  for (int f = 0; f < mesh.faceCount(); ++f)
  {
    const double z =
        (mesh.V(mesh.F(f, 0), 2) + mesh.V(mesh.F(f, 1), 2) + mesh.V(mesh.F(f, 2), 2)) / 3.0;
    significant->SetValue(f, z > 25.0 ? 1.0 : 0.0);
  }
  poly->GetCellData()->AddArray(significant);
  return poly;
}

} // namespace

TEST(Figures, ABinaryMapHasALegendOfItsTwoColoursNotAColourScale)
{
  if (!std::getenv("DISPLAY"))
  {
    GTEST_SKIP() << "no X display (run under xvfb-run)";
  }
  TriangleMesh mesh;
  CylindricalMap map;
  SurfacePanel panel;
  panel.surface = halfSignificantCylinder(mesh, map);
  panel.cellArray = "Significant";
  panel.range = {0.0, 1.0};
  panel.colorBarTitle = "at FDR 0.05";
  panel.categories = {{0.0, "not significant", {0.78, 0.78, 0.78}},
                      {1.0, "significant", {0.85, 0.12, 0.1}}};
  SurfaceCamera side;
  side.direction = {0.0, 1.0, 0.0};
  renderSurfacePanels({panel}, 500, 400, temporaryPng("binary"), side);
  const Picture binary = readPicture(temporaryPng("binary"));
  // The legend's swatches are the two colours exactly (unshaded), and no colour of a scale.
  const int red = binary.count([](const unsigned char* p) { return near(p, 217, 31, 26); });
  const int grey = binary.count([](const unsigned char* p) { return near(p, 199, 199, 199); });
  EXPECT_GT(red, 500);
  EXPECT_GT(grey, 500);
  EXPECT_EQ(binary.count(rainbowGreen), 0);
  // The same map with a continuous colour bar (the control): its greens are there.
  panel.categories.clear();
  renderSurfacePanels({panel}, 500, 400, temporaryPng("scale"), side);
  const Picture scale = readPicture(temporaryPng("scale"));
  EXPECT_GT(scale.count(rainbowGreen), 200);
}

TEST(Figures, AFlatViewWithAxesKeepsItsRectangleInsideMarginsAndFramesIt)
{
  if (!std::getenv("DISPLAY"))
  {
    GTEST_SKIP() << "no X display (run under xvfb-run)";
  }
  TriangleMesh mesh;
  CylindricalMap map;
  vtkSmartPointer<vtkPolyData> poly = halfSignificantCylinder(mesh, map);
  const FlatMesh flat = unfoldToRectangle(mesh, map);
  const Centreline centreline = computeCentreline(mesh, map);
  const Eigen::MatrixX3d normals = flatSurfaceNormals(flat, vertexNormals(mesh));
  FlatPanel panel;
  panel.flat =
      flatPolyData(flat, centrelineViewNormals(flat, normals, centreline), normals, poly, 1.0);
  panel.overlay = "Significant";
  panel.categories = {{0.0, "not significant", {0.78, 0.78, 0.78}},
                      {1.0, "significant", {0.85, 0.12, 0.1}}};
  panel.title = "unfolded";
  const int W = 620, H = 900;
  // Where the rectangle lies: the longest run of rows more than half lit (the background is
  // dark; text rows are lit in few pixels, the legend in few rows), and the columns lit in most
  // of those rows.
  const auto box = [&](const Picture& p)
  {
    const auto lit = [](const unsigned char* c) { return c[0] + c[1] + c[2] > 270; };
    int bestStart = 0, bestLength = 0, start = -1;
    for (int y = 0; y <= H; ++y)
    {
      const bool full = y < H && p.count(lit, 0, y, W, y + 1) > W / 2;
      if (full && start < 0)
      {
        start = y;
      }
      if (!full && start >= 0)
      {
        if (y - start > bestLength)
        {
          bestStart = start;
          bestLength = y - start;
        }
        start = -1;
      }
    }
    int x0 = W, x1 = -1;
    for (int x = 0; x < W; ++x)
    {
      if (p.count(lit, x, bestStart, x + 1, bestStart + bestLength) > bestLength / 2)
      {
        x0 = std::min(x0, x);
        x1 = std::max(x1, x);
      }
    }
    return std::array<int, 4>{x0, bestStart, x1, bestStart + bestLength - 1};
  };
  renderFlatViews({panel}, W, H, temporaryPng("plain"));
  const std::array<int, 4> plain = box(readPicture(temporaryPng("plain")));
  panel.axes = true;
  panel.bottomEnd = "axial 0: the inferior end";
  panel.topEnd = "axial 1: the superior end";
  panel.angleZero = "0 faces anterior";
  renderFlatViews({panel}, W, H, temporaryPng("axes"));
  const Picture axes = readPicture(temporaryPng("axes"));
  const std::array<int, 4> inside = box(axes);
  std::cout << "tissue without axes x " << plain[0] << "-" << plain[2] << ", y " << plain[1] << "-"
            << plain[3] << "; with axes x " << inside[0] << "-" << inside[2] << ", y " << inside[1]
            << "-" << inside[3] << "\n";
  // Without axes the rectangle (2 pi x 8 in 620 x 900 pixels: 98.7 pixels a unit) spans the
  // width and 790 rows; with them it lies inside margins for the tick labels (left), the
  // title (top) and the legend (bottom).
  EXPECT_LE(plain[0], 1);
  EXPECT_GE(plain[2], W - 2);
  EXPECT_NEAR(plain[3] - plain[1] + 1, 790, 3);
  EXPECT_GE(inside[0], 50);
  EXPECT_GE(inside[1], 60);
  EXPECT_LE(inside[3], H - 150);
  // Ticks (light grey) left of the rectangle, one every tenth of the length, and tick labels
  // under it.
  const int ticks = axes.count([](const unsigned char* p) { return near(p, 217, 217, 217, 8); },
                               inside[0] - 9, inside[1], inside[0] - 2, inside[3] + 1);
  EXPECT_GE(ticks, 11) << "no axial ticks";
  const int labels =
      axes.count([](const unsigned char* p) { return p[0] > 200 && p[1] > 200 && p[2] > 200; },
                 inside[0] - 40, inside[3] + 4, inside[2] + 40, inside[3] + 80);
  EXPECT_GT(labels, 40) << "no tick labels under the rectangle";
}
