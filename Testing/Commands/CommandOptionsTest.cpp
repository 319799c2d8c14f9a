// The options that take places and sizes, each checked where it lands: points on the command
// line are LPS (as Slicer sends them) and must reach the right place in the RAS scene, and
// sizes must come out as asked. Run through the `tubular` command as a user would.
#include "IO/ImageIO.h"
#include "IO/MeshConversion.h"
#include "IO/MeshIO.h"
#include "Mesh/MeshConnectivity.h"
#include "Mesh/MeshTopology.h"
#include "Parameterization/CylindricalMap.h"
#include "Phantoms/TubePhantoms.h"
#include "RunProcess.h"
#include "Scene/ArrayNames.h"
#include "ScratchFiles.h"

#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkIdList.h>
#include <vtkImageData.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

using namespace tubular;
namespace fs = std::filesystem;

namespace
{

const std::string kTubular = TUBULAR_COMMAND;

std::string scratch(const std::string& name)
{
  return test::scratchPath("tubular-options", name);
}

// A label map (1 mm voxels, RAS origin (-30, -20, 0)) of two straight tubes along z, closed at
// both ends: a thin one (radius 3 mm) around RAS x = +12 and a thick one (radius 6 mm) around
// RAS x = -12, both around y = 0, from z = 4 to z = 36 mm.
std::string writeTwoTubes()
{
  const int nx = 60, ny = 40, nz = 40;
  vtkNew<vtkImageData> image;
  image->SetDimensions(nx, ny, nz);
  image->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  vtkNew<vtkMatrix4x4> ijkToRas;
  ijkToRas->SetElement(0, 3, -30.0);
  ijkToRas->SetElement(1, 3, -20.0);
  for (int k = 0; k < nz; ++k)
  {
    for (int j = 0; j < ny; ++j)
    {
      for (int i = 0; i < nx; ++i)
      {
        const double x = i - 30.0, y = j - 20.0, z = k;
        const bool inside =
            z >= 4 && z <= 36 && (std::hypot(x - 12.0, y) <= 3.0 || std::hypot(x + 12.0, y) <= 6.0);
        *static_cast<unsigned char*>(image->GetScalarPointer(i, j, k)) = inside ? 1 : 0;
      }
    }
  }
  const std::string path = scratch("two-tubes.nrrd");
  writeImage(image, ijkToRas, path);
  return path;
}

void expectSucceeded(const test::ProcessResult& result)
{
  ASSERT_EQ(result.exitCode, 0) << result.err;
}

double bound(vtkPolyData* surface, int index)
{
  double bounds[6];
  surface->GetBounds(bounds);
  return bounds[index];
}

} // namespace

TEST(CommandOptions, ASeedInLpsPicksTheComponentAtThatRasPoint)
{
  const std::string labels = writeTwoTubes(), output = scratch("seeded.vtp");
  // The thin tube is at RAS (12, 0, 20): LPS (-12, 0, 20). Without a seed the thick one wins.
  expectSucceeded(test::runProcess(
      kTubular, {"segment", labels, output, "--labels", "1", "--seed", "-12,0,20"}));
  vtkSmartPointer<vtkPolyData> seeded = readSurface(output);
  EXPECT_GT(bound(seeded, 0), 8.0);
  EXPECT_LT(bound(seeded, 1), 16.0);
  expectSucceeded(test::runProcess(kTubular, {"segment", labels, output, "--labels", "1"}));
  vtkSmartPointer<vtkPolyData> largest = readSurface(output);
  EXPECT_LT(bound(largest, 1), -5.0);
}

TEST(CommandOptions, AClipBoxInLpsKeepsWhatLiesInsideItInRas)
{
  const std::string labels = writeTwoTubes(), output = scratch("clipped.vtp");
  // LPS x in [-20, -5] is RAS x in [5, 20]: only the thin tube (the thick one is larger and
  // would win otherwise).
  expectSucceeded(test::runProcess(
      kTubular, {"segment", labels, output, "--labels", "1", "--clipBox", "-20,-5,-10,10,0,40"}));
  vtkSmartPointer<vtkPolyData> clipped = readSurface(output);
  EXPECT_GT(bound(clipped, 0), 4.0);
  EXPECT_LT(bound(clipped, 1), 21.0);
}

TEST(CommandOptions, OpeningPointsInLpsOpenTheSurfaceThere)
{
  const std::string labels = writeTwoTubes(), output = scratch("opened.vtp");
  // The ends of the thick tube: RAS (-12, 0, 4) and (-12, 0, 36), LPS (12, 0, 4), (12, 0, 36).
  expectSucceeded(
      test::runProcess(kTubular, {"segment", labels, output, "--labels", "1", "--openingPoint",
                                  "12,0,4", "--openingPoint", "12,0,36", "--openingRadius", "3"}));
  const TriangleMesh opened = toTriangleMesh(readSurface(output));
  const auto loops = boundaryLoops(opened, buildConnectivity(opened));
  ASSERT_EQ(loops.size(), 2u);
  std::vector<double> heights;
  for (const auto& loop : loops)
  {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (int v : loop)
    {
      centre += opened.V.row(v).transpose();
    }
    centre /= static_cast<double>(loop.size());
    EXPECT_NEAR(centre.x(), -12.0, 1.0);
    EXPECT_NEAR(centre.y(), 0.0, 1.0);
    heights.push_back(centre.z());
  }
  std::sort(heights.begin(), heights.end());
  EXPECT_NEAR(heights[0], 4.0, 1.5);
  EXPECT_NEAR(heights[1], 36.0, 1.5);
}

TEST(CommandOptions, DecimationReachesTheTargetAndKeepsTheTopology)
{
  const std::string labels = writeTwoTubes(), full = scratch("full.vtp"),
                    decimated = scratch("decimated.vtp");
  expectSucceeded(
      test::runProcess(kTubular, {"segment", labels, full, "--labels", "1", "--opening", "ends"}));
  expectSucceeded(test::runProcess(kTubular, {"segment", labels, decimated, "--labels", "1",
                                              "--opening", "ends", "--targetTriangles", "1500"}));
  const TriangleMesh before = toTriangleMesh(readSurface(full));
  const TriangleMesh after = toTriangleMesh(readSurface(decimated));
  ASSERT_GT(before.faceCount(), 3000);
  EXPECT_NEAR(after.faceCount(), 1500, 75);
  const TopologyReport topology = analyzeTopology(after);
  EXPECT_EQ(topology.boundaryLoopSizes.size(), 2u);
  EXPECT_EQ(topology.genus, 0);
  EXPECT_EQ(topology.componentCount, 1);
}

TEST(CommandOptions, TheFirstEndPointInLpsGetsAxialCoordinateZero)
{
  const std::string tube = scratch("cylinder.vtp"), output = scratch("mapped.vtp");
  // A cylinder along x from 0 to 20 mm (RAS): its ends are told apart by x, which LPS negates.
  TriangleMesh cylinder = phantoms::openCylinder(2.0, 20.0, 24, 30);
  cylinder.V.col(0).swap(cylinder.V.col(2));
  writeSurface(toPolyData(cylinder), tube);
  for (const double x : {0.0, 20.0})
  {
    const std::string lps = std::to_string(-x) + ",0,0";
    expectSucceeded(test::runProcess(
        kTubular, {"param", tube, output, "--method", "conformal", "--firstEndPoint", lps}));
    vtkSmartPointer<vtkPolyData> mapped = readSurface(output);
    vtkDataArray* uv = mapped->GetPointData()->GetArray(arrays::CylindricalCoordinates);
    ASSERT_NE(uv, nullptr);
    int atZero = 0;
    for (vtkIdType v = 0; v < mapped->GetNumberOfPoints(); ++v)
    {
      if (uv->GetComponent(v, 1) < 1e-9)
      {
        double p[3];
        mapped->GetPoint(v, p);
        ASSERT_NEAR(p[0], x, 1e-6) << "the end at axial 0 is not the one nearest LPS " << lps;
        ++atZero;
      }
    }
    EXPECT_EQ(atZero, 24);
  }
}

TEST(CommandOptions, TheDisplayModelCarriesTextureCoordinatesWithTheSeamDuplicated)
{
  const std::string tube = scratch("vessel.vtp"), output = scratch("vessel-map.vtp"),
                    display = scratch("vessel-display.vtp");
  writeSurface(toPolyData(phantoms::curvedVessel(3.0, 30.0, 24, 40)), tube);
  expectSucceeded(test::runProcess(kTubular, {"param", tube, output, "--displayModel", display}));
  vtkSmartPointer<vtkPolyData> mapped = readSurface(output);
  vtkSmartPointer<vtkPolyData> shown = readSurface(display);
  vtkDataArray* texture = shown->GetPointData()->GetTCoords();
  ASSERT_NE(texture, nullptr);
  vtkDataArray* uv = shown->GetPointData()->GetArray(arrays::CylindricalCoordinates);
  ASSERT_NE(uv, nullptr);
  EXPECT_GT(shown->GetNumberOfPoints(), mapped->GetNumberOfPoints());
  EXPECT_EQ(shown->GetNumberOfPolys(), mapped->GetNumberOfPolys());
  // Texture coordinates are (angle, axial) / 2 pi; every triangle's are continuous, across the
  // seam too (its copies go on past 1), so a repeating texture shows no zipper.
  for (vtkIdType v = 0; v < shown->GetNumberOfPoints(); ++v)
  {
    ASSERT_NEAR(texture->GetComponent(v, 0), uv->GetComponent(v, 0) / kTwoPi, 1e-6);
    ASSERT_NEAR(texture->GetComponent(v, 1), uv->GetComponent(v, 1) / kTwoPi, 1e-6);
  }
  vtkNew<vtkIdList> corners;
  int across = 0;
  for (vtkIdType c = 0; c < shown->GetNumberOfPolys(); ++c)
  {
    shown->GetPolys()->GetCellAtId(c, corners);
    double low = 10.0, high = -10.0;
    for (vtkIdType k = 0; k < corners->GetNumberOfIds(); ++k)
    {
      low = std::min(low, texture->GetComponent(corners->GetId(k), 0));
      high = std::max(high, texture->GetComponent(corners->GetId(k), 0));
    }
    ASSERT_LT(high - low, 0.25) << "triangle " << c << " jumps across the seam";
    across += high > 1.0;
  }
  EXPECT_GT(across, 0); // some triangles straddle the seam and use the copies
}

TEST(CommandOptions, AParameterizedModelIsUnfoldedWithItsOwnCoordinates)
{
  const std::string tube = scratch("chain.vtp"), mapped = scratch("chain-map.vtp"),
                    flat = scratch("chain-flat.vtp");
  writeSurface(toPolyData(phantoms::curvedVessel(3.0, 30.0, 24, 40)), tube);
  expectSucceeded(test::runProcess(kTubular, {"param", tube, mapped, "--method", "conformal"}));
  // "none" refuses any model that would need parameterizing: the coordinates must be read.
  const test::ProcessResult unfolded =
      test::runProcess(kTubular, {"unfold", mapped, flat, "--method", "none"});
  expectSucceeded(unfolded);
  vtkSmartPointer<vtkPolyData> parameterized = readSurface(mapped);
  vtkSmartPointer<vtkPolyData> flattened = readSurface(flat);
  const double h =
      parameterized->GetFieldData()->GetArray(arrays::CylinderLength)->GetComponent(0, 0);
  EXPECT_NEAR(flattened->GetFieldData()->GetArray(arrays::CylinderLength)->GetComponent(0, 0), h,
              1e-12);
  EXPECT_NEAR(bound(flattened, 3), h, 1e-9);      // the rectangle is h tall
  EXPECT_NEAR(bound(flattened, 1), kTwoPi, 1e-9); // and 2 pi wide
}
