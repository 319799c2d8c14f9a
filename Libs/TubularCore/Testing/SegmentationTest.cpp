#include "Core/Errors.h"
#include "IO/ImageConversion.h"
#include "IO/ImageIO.h"
#include "IO/MeshConversion.h"
#include "Mesh/Handles.h"
#include "Mesh/MeshGeometry.h"
#include "Mesh/MeshTopology.h"
#include "Phantoms/CTPhantoms.h"
#include "Scene/vtkTubularLabelMapNode.h"
#include "Scene/vtkTubularModelNode.h"
#include "Scene/vtkTubularParameterNode.h"
#include "Scene/vtkTubularScene.h"
#include "Scene/vtkTubularTableNode.h"
#include "Scene/vtkTubularVolumeNode.h"
#include "Segmentation/MaskFilters.h"
#include "Segmentation/SegmentationPipeline.h"
#include "Segmentation/SurfaceExtraction.h"
#include "Segmentation/VoxelMask.h"
#include "Segmentation/vtkTubularSegmentationLogic.h"

#include <vtkCallbackCommand.h>
#include <vtkCell.h>
#include <vtkCellData.h>
#include <vtkCommand.h>
#include <vtkImageData.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkTable.h>
#include <vtkVariant.h>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numeric>
#include <unistd.h>

#include "Mesh/MeshConnectivity.h"

using namespace tubular;
namespace fs = std::filesystem;

namespace
{

std::string scratch(const std::string& name)
{
  return (fs::temp_directory_path() / ("tubular-seg-" + std::to_string(getpid()) + "-" + name))
      .string();
}

// A small CT colon phantom: a tube of radius 7 mm through a 200 x 200 x 180 volume.
phantoms::CTColonSpec smallColon()
{
  phantoms::CTColonSpec spec;
  spec.size = {200, 200, 180};
  spec.colonLength = 300.0;
  spec.radius = 7.0;
  spec.folds = false;
  spec.polyps = 0;
  spec.gasPockets = 3;
  return spec;
}

// A tilted scanner frame: rotations about two axes, optionally mirrored.
Eigen::Matrix3d tilted(bool mirrored)
{
  Eigen::Matrix3d d = (Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()) *
                       Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 1, 0).normalized()))
                          .toRotationMatrix();
  if (mirrored)
  {
    d.col(0) = -d.col(0);
  }
  return d;
}

struct Distances
{
  double mean = 0.0, p95 = 0.0, max = 0.0;
};

Distances wallDistances(const phantoms::CTColonPhantom& phantom, vtkPolyData* surface)
{
  std::vector<double> d(static_cast<size_t>(surface->GetNumberOfPoints()));
  for (vtkIdType v = 0; v < surface->GetNumberOfPoints(); ++v)
  {
    double p[3];
    surface->GetPoint(v, p);
    d[static_cast<size_t>(v)] = std::abs(phantom.tubeWallDistance({p[0], p[1], p[2]}));
  }
  Distances result;
  result.mean = std::accumulate(d.begin(), d.end(), 0.0) / d.size();
  std::sort(d.begin(), d.end());
  result.p95 = d[static_cast<size_t>(0.95 * (d.size() - 1))];
  result.max = d.back();
  return result;
}

// A mask of `size` voxels with the listed voxels set.
VoxelMask maskWith(const std::array<int, 3>& size, const std::vector<std::array<int, 3>>& set)
{
  VoxelMask mask(size, {0, 0, 0});
  for (const auto& v : set)
  {
    mask.voxels[mask.index(v[0], v[1], v[2])] = 1;
  }
  return mask;
}

// Sets a solid box of voxels [low, high] (inclusive).
void setBox(VoxelMask& mask, const std::array<int, 3>& low, const std::array<int, 3>& high)
{
  for (int k = low[2]; k <= high[2]; ++k)
    for (int j = low[1]; j <= high[1]; ++j)
      for (int i = low[0]; i <= high[0]; ++i)
        mask.voxels[mask.index(i, j, k)] = 1;
}

TopologyReport surfaceTopology(const VoxelMask& mask)
{
  vtkNew<vtkMatrix4x4> identity;
  return analyzeTopology(toTriangleMesh(extractMaskSurface(mask, identity)));
}

// Fraction of faces whose normal points away from the nearest centreline point.
double outwardFraction(vtkPolyData* surface, const std::vector<Eigen::Vector3d>& centreline)
{
  const TriangleMesh mesh = toTriangleMesh(surface);
  int outward = 0;
  for (int f = 0; f < mesh.faceCount(); ++f)
  {
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)),
                          c = mesh.V.row(mesh.F(f, 2));
    const Eigen::Vector3d centroid = (a + b + c) / 3.0, normal = (b - a).cross(c - a);
    double best = 1e300;
    Eigen::Vector3d nearest = centreline.front();
    for (size_t s = 0; s + 1 < centreline.size(); ++s)
    {
      const Eigen::Vector3d ab = centreline[s + 1] - centreline[s];
      const double t = std::clamp((centroid - centreline[s]).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
      const Eigen::Vector3d q = centreline[s] + t * ab;
      if ((centroid - q).squaredNorm() < best)
      {
        best = (centroid - q).squaredNorm();
        nearest = q;
      }
    }
    outward += normal.dot(centroid - nearest) > 0.0;
  }
  return static_cast<double>(outward) / mesh.faceCount();
}

std::string thrownMessage(const std::function<void()>& work)
{
  try
  {
    work();
  }
  catch (const Error& error)
  {
    return error.what();
  }
  return "";
}

// A label map volume (int16) of a ball of label 3 and, apart from it, a noise blob.
vtkSmartPointer<vtkImageData> labelledBall(vtkMatrix4x4* ijkToRas, bool withBlob)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(40, 36, 32);
  image->AllocateScalars(VTK_SHORT, 1);
  auto* v = static_cast<short*>(image->GetScalarPointer());
  for (int k = 0; k < 32; ++k)
    for (int j = 0; j < 36; ++j)
      for (int i = 0; i < 40; ++i)
      {
        const double r =
            std::sqrt((i - 18.0) * (i - 18.0) + (j - 17.0) * (j - 17.0) + (k - 15.0) * (k - 15.0));
        short label = r < 10.0 ? 3 : 0;
        if (withBlob && i >= 34 && i <= 35 && j >= 30 && j <= 31 && k == 28)
        {
          label = 3;
        }
        v[i + 40 * (j + 36 * k)] = label;
      }
  ijkToRas->Identity();
  ijkToRas->SetElement(0, 0, -0.9); // LPS-like i axis, mirrored
  ijkToRas->SetElement(1, 1, 1.1);
  ijkToRas->SetElement(2, 2, 1.3);
  ijkToRas->SetElement(0, 3, 12.0);
  ijkToRas->SetElement(1, 3, -7.0);
  ijkToRas->SetElement(2, 3, 30.0);
  return image;
}

} // namespace

TEST(VoxelMask, RepairLeavesNoAmbiguousCubeAndGivesAManifold)
{
  for (const auto repair : {ManifoldRepair::Fill, ManifoldRepair::Carve})
  {
    // Random noise is full of diagonal contacts.
    VoxelMask mask({24, 20, 18}, {0, 0, 0});
    std::uint64_t state = 12345;
    for (int k = 1; k < 17; ++k)
      for (int j = 1; j < 19; ++j)
        for (int i = 1; i < 23; ++i)
        {
          state = state * 6364136223846793005ull + 1442695040888963407ull;
          mask.voxels[mask.index(i, j, k)] = (state >> 60) < 7 ? 1 : 0;
        }
    const VoxelMask before = mask;
    ASSERT_GT(countAmbiguousConfigurations(mask), 100u);
    const size_t changed = makeManifold(mask, repair);
    EXPECT_GT(changed, 0u);
    EXPECT_EQ(countAmbiguousConfigurations(mask), 0u);
    for (size_t v = 0; v < mask.voxels.size(); ++v)
    {
      // Fill only adds, carve only removes.
      if (repair == ManifoldRepair::Fill)
        EXPECT_GE(mask.voxels[v], before.voxels[v]);
      else
        EXPECT_LE(mask.voxels[v], before.voxels[v]);
    }
    const TopologyReport t = surfaceTopology(mask);
    EXPECT_EQ(t.nonManifoldEdgeCount, 0);
    EXPECT_EQ(t.nonManifoldVertexCount, 0);
    EXPECT_TRUE(t.isClosed());
    EXPECT_TRUE(t.orientable);
    EXPECT_EQ(t.degenerateFaceCount, 0);
  }
}

TEST(VoxelMask, PartsTouchingOnlyDiagonallyAreJoinedOrSeparated)
{
  // Two cubes meeting along an edge, and two meeting at a corner: 26- but not 6-connected.
  for (const bool corner : {false, true})
  {
    VoxelMask mask({14, 14, 14}, {0, 0, 0});
    setBox(mask, {2, 2, 2}, {5, 5, 5});
    if (corner)
      setBox(mask, {6, 6, 6}, {9, 9, 9});
    else
      setBox(mask, {6, 6, 2}, {9, 9, 5});
    EXPECT_EQ(componentSizes(mask).size(), 2u);
    EXPECT_GT(countAmbiguousConfigurations(mask), 0u);

    VoxelMask filled = mask, carved = mask;
    makeManifold(filled, ManifoldRepair::Fill);
    makeManifold(carved, ManifoldRepair::Carve);
    const TopologyReport joined = surfaceTopology(filled);
    EXPECT_TRUE(joined.isCleanManifold());
    EXPECT_EQ(joined.genus, 0);
    EXPECT_EQ(componentSizes(filled).size(), 1u);
    EXPECT_EQ(countAmbiguousConfigurations(filled), 0u);
    EXPECT_EQ(countAmbiguousConfigurations(carved), 0u);
    const TopologyReport apart = surfaceTopology(carved);
    EXPECT_EQ(apart.componentCount, 2);
    EXPECT_EQ(apart.nonManifoldEdgeCount + apart.nonManifoldVertexCount, 0);
  }
}

TEST(VoxelMask, FarthestPairFindsTheEndsOfABentTube)
{
  // An L-shaped bar: its ends are the far ends of the two arms.
  VoxelMask mask({40, 30, 6}, {0, 0, 0});
  setBox(mask, {2, 2, 2}, {37, 4, 3});
  setBox(mask, {35, 2, 2}, {37, 27, 3});
  auto ends = farthestVoxelPair(mask);
  std::sort(ends.begin(), ends.end(), [](const auto& a, const auto& b) { return a[1] < b[1]; });
  EXPECT_EQ(ends[0][0], 2);
  EXPECT_EQ(ends[1][1], 27);
  EXPECT_THROW(farthestVoxelPair(VoxelMask({4, 4, 4}, {0, 0, 0})), InvalidInputError);
}

TEST(MaskFilters, ComponentsCavitiesAndClosing)
{
  VoxelMask mask({30, 30, 30}, {0, 0, 0});
  setBox(mask, {3, 3, 3}, {14, 14, 14});    // 1728 voxels
  setBox(mask, {20, 20, 20}, {22, 22, 22}); // 27 voxels
  EXPECT_EQ(componentSizes(mask), (std::vector<size_t>{1728, 27}));
  VoxelMask small = mask;
  EXPECT_EQ(removeSmallComponents(small, 50), 1u);
  EXPECT_EQ(small.count(), 1728u);
  VoxelMask seeded = mask;
  EXPECT_EQ(keepComponentAt(seeded, {21, 21, 21}).voxels, 27u);
  EXPECT_EQ(seeded.count(), 27u);
  EXPECT_EQ(keepComponentAt(seeded, {0, 0, 0}).voxels, 0u);

  // A hollow box: the cavity is filled, a box open to the outside is not.
  VoxelMask hollow({16, 16, 16}, {0, 0, 0});
  setBox(hollow, {2, 2, 2}, {13, 13, 13});
  VoxelMask inner({16, 16, 16}, {0, 0, 0});
  for (int k = 4; k <= 11; ++k)
    for (int j = 4; j <= 11; ++j)
      for (int i = 4; i <= 11; ++i)
        hollow.voxels[hollow.index(i, j, k)] = 0;
  EXPECT_EQ(fillCavities(hollow), 512u);
  EXPECT_EQ(hollow.count(), 12u * 12u * 12u);

  // Closing bridges a gap of two voxels between two bars and keeps their outer faces.
  VoxelMask bars({30, 14, 14}, {0, 0, 0});
  setBox(bars, {4, 4, 4}, {12, 9, 9});
  setBox(bars, {15, 4, 4}, {23, 9, 9});
  closeMask(bars, 2);
  EXPECT_EQ(componentSizes(bars).size(), 1u);
  EXPECT_TRUE(bars.at(13, 6, 6) && bars.at(14, 6, 6));
  EXPECT_FALSE(bars.at(3, 6, 6) || bars.at(24, 6, 6) || bars.at(8, 3, 6));
}

TEST(Handles, ARingHasOneHandleAndItsLoopGoesAroundTheRing)
{
  // A square ring of voxels around the z axis: genus 1.
  VoxelMask ring({30, 30, 10}, {0, 0, 0});
  setBox(ring, {3, 3, 3}, {26, 26, 6});
  for (int k = 3; k <= 6; ++k)
    for (int j = 9; j <= 20; ++j)
      for (int i = 9; i <= 20; ++i)
        ring.voxels[ring.index(i, j, k)] = 0;
  vtkNew<vtkMatrix4x4> identity;
  const TriangleMesh mesh = toTriangleMesh(extractMaskSurface(ring, identity));
  ASSERT_EQ(analyzeTopology(mesh).genus, 1);
  const std::vector<HandleLoop> loops = findHandleLoops(mesh);
  ASSERT_EQ(loops.size(), 1u);
  // The shorter generator goes around the ring's bar (perimeter about 2 x (6 + 4) = 20), not
  // along the ring (about 4 x 20).
  EXPECT_LT(loops[0].length, 30.0);
  const Eigen::Vector3d p = loops[0].location;
  EXPECT_TRUE(p.x() < 9.5 || p.x() > 19.5 || p.y() < 9.5 || p.y() > 19.5) << p.transpose();
  // A sphere has none.
  VoxelMask ball({12, 12, 12}, {0, 0, 0});
  setBox(ball, {3, 3, 3}, {8, 8, 8});
  EXPECT_TRUE(findHandleLoops(toTriangleMesh(extractMaskSurface(ball, identity))).empty());
}

TEST(CTSegmentation, ColonLumenLiesOnTheAnalyticWall)
{
  for (const bool mirrored : {false, true})
  {
    phantoms::CTColonSpec spec = smallColon();
    spec.direction = tilted(mirrored);
    const phantoms::CTColonPhantom phantom = phantoms::ctColonPhantom(spec);
    vtkNew<vtkMatrix4x4> ijkToRas;
    vtkSmartPointer<vtkImageData> image = toImageData(phantom.image, ijkToRas);
    ASSERT_EQ(ijkToRas->Determinant() < 0.0, mirrored);
    const double voxel = 0.78; // the smallest spacing

    // Default settings: smoothed and opened.
    const SegmentationResult result = segmentImage(image, ijkToRas, colonLumenSettings());
    const Distances d = wallDistances(phantom, result.surface);
    EXPECT_LE(d.mean, 0.5 * voxel) << "mirrored " << mirrored;
    EXPECT_LE(d.p95, 1.0 * voxel);
    const TopologyReport& t = result.topology;
    EXPECT_TRUE(t.isCleanManifold());
    EXPECT_EQ(t.componentCount, 1);
    EXPECT_EQ(t.boundaryLoopSizes.size(), 2u);
    EXPECT_EQ(t.genus, 0);
    EXPECT_TRUE(tubeProblems(t).empty());
    EXPECT_GT(outwardFraction(result.surface, phantom.centreline), 0.999);
    // The openings are at the poles of the two rounded ends of the colon.
    const auto& line = phantom.centreline;
    const Eigen::Vector3d first =
        line.front() + spec.radius * (line.front() - line[3]).normalized();
    const Eigen::Vector3d last =
        line.back() + spec.radius * (line.back() - line[line.size() - 4]).normalized();
    for (const auto& centre : result.openingCentres)
    {
      const Eigen::Vector3d c(centre[0], centre[1], centre[2]);
      EXPECT_LT(std::min((c - first).norm(), (c - last).norm()), 0.3 * spec.radius)
          << c.transpose();
    }

    // Without smoothing or closing, every vertex is halfway between a voxel inside and one
    // outside: within half a voxel of the wall.
    SegmentationSettings raw = colonLumenSettings();
    raw.smoothing = 0.0;
    raw.opening = SegmentationSettings::Opening::None;
    const SegmentationResult exact = segmentImage(image, ijkToRas, raw);
    EXPECT_LE(wallDistances(phantom, exact.surface).max, 0.5 * 0.8 + 1e-9);
    EXPECT_TRUE(exact.topology.isClosed());
    EXPECT_EQ(exact.topology.genus, 0);
    EXPECT_GT(outwardFraction(exact.surface, phantom.centreline), 0.999);
  }
}

TEST(CTSegmentation, TaggedFluidIsCleansedAndTheWallUnderItLiesAsCloseAsUnderAir)
{
  for (const bool prone : {false, true})
  {
    phantoms::CTColonSpec spec = smallColon();
    spec.direction = tilted(false);
    spec.fluidDepth = 0.4 * spec.radius;
    spec.prone = prone;
    const phantoms::CTColonPhantom phantom = phantoms::ctColonPhantom(spec);
    ASSERT_FALSE(phantom.fluidPools.empty());
    vtkNew<vtkMatrix4x4> ijkToRas;
    vtkSmartPointer<vtkImageData> image = toImageData(phantom.image, ijkToRas);

    const auto measure =
        [&](vtkPolyData* surface, Distances& air, Distances& fluid, double& farFraction)
    {
      std::vector<double> underAir, underFluid;
      int far = 0;
      for (vtkIdType v = 0; v < surface->GetNumberOfPoints(); ++v)
      {
        double p[3];
        surface->GetPoint(v, p);
        const Eigen::Vector3d x(p[0], p[1], p[2]);
        const double d = std::abs(phantom.tubeWallDistance(x));
        far += d > 1.0;
        bool pooled = false;
        const double h = phantom.heightAboveBottom(x, &pooled);
        // Away from the level itself (1 mm either side), where the wall meets the fluid's
        // surface.
        if (pooled && h < phantom.fluidDepth - 1.0)
        {
          underFluid.push_back(d);
        }
        else if (!pooled || h > phantom.fluidDepth + 1.0)
        {
          underAir.push_back(d);
        }
      }
      const auto summary = [](std::vector<double> d)
      {
        Distances r;
        if (d.empty())
        {
          return r;
        }
        r.mean = std::accumulate(d.begin(), d.end(), 0.0) / d.size();
        std::sort(d.begin(), d.end());
        r.p95 = d[static_cast<size_t>(0.95 * (d.size() - 1))];
        r.max = d.back();
        return r;
      };
      air = summary(underAir);
      fluid = summary(underFluid);
      farFraction = static_cast<double>(far) / surface->GetNumberOfPoints();
      return std::make_pair(underAir.size(), underFluid.size());
    };

    const SegmentationResult cleansed = segmentImage(image, ijkToRas, colonLumenSettings());
    EXPECT_GT(cleansed.fluidVoxels, 1000u);
    EXPECT_GT(cleansed.fluidBandVoxels, 100u);
    Distances air, fluid;
    double farFraction = 0.0;
    const auto counts = measure(cleansed.surface, air, fluid, farFraction);
    ASSERT_GT(counts.first, 1000u);
    ASSERT_GT(counts.second, 500u);
    EXPECT_LE(fluid.mean, 1.5 * air.mean)
        << "prone " << prone << ": fluid " << fluid.mean << " mm, air " << air.mean << " mm";
    EXPECT_LE(fluid.p95, 1.5 * air.p95) << "fluid " << fluid.p95 << ", air " << air.p95;
    // The air-fluid level left no surface of its own.
    EXPECT_LT(farFraction, 0.005);
    EXPECT_TRUE(cleansed.topology.isCleanManifold());
    EXPECT_EQ(cleansed.topology.boundaryLoopSizes.size(), 2u);
    std::printf("prone %d: wall distance under air mean %.3f p95 %.3f mm (%zu vertices), under "
                "fluid mean %.3f p95 %.3f mm (%zu vertices); %zu fluid and %zu band voxels\n",
                prone, air.mean, air.p95, counts.first, fluid.mean, fluid.p95, counts.second,
                cleansed.fluidVoxels, cleansed.fluidBandVoxels);

    // Without the cleansing the surface stops at the level: far from the wall.
    SegmentationSettings plain = colonLumenSettings();
    plain.taggedFluidLower.reset();
    const SegmentationResult uncleansed = segmentImage(image, ijkToRas, plain);
    measure(uncleansed.surface, air, fluid, farFraction);
    EXPECT_GT(farFraction, 0.05);
  }
}

TEST(CTSegmentation, ACollapsedColonGivesItsSegmentsInOrderWithTheirGaps)
{
  phantoms::CTColonSpec spec = smallColon();
  spec.direction = tilted(true);
  spec.collapsed = {{0.3, 0.36}, {0.62, 0.69}};
  const phantoms::CTColonPhantom phantom = phantoms::ctColonPhantom(spec);
  ASSERT_EQ(phantom.collapsed.size(), 2u);
  vtkNew<vtkMatrix4x4> ijkToRas;
  vtkSmartPointer<vtkImageData> image = toImageData(phantom.image, ijkToRas);
  SegmentationSettings settings = colonLumenSettings();
  // The small phantom's segments hold some 14 mL; its gas pockets at most 2.2 mL.
  settings.segmentMinimumVolume = 3000.0;
  const SegmentationResult result = segmentImage(image, ijkToRas, settings);
  ASSERT_EQ(result.segments.size(), 3u) << result.report();
  EXPECT_EQ(result.topology.componentCount, 3);
  EXPECT_EQ(result.topology.boundaryLoopSizes.size(), 6u);
  EXPECT_NE(result.report().find("segment 2 of 3"), std::string::npos) << result.report();
  std::printf("%s", result.report().c_str());

  // Each segment's place along the phantom's centreline: in order (one way or the other), and
  // the gaps are the collapsed stretches.
  const auto& line = phantom.centreline;
  const auto arcIndex = [&](const Eigen::Vector3d& p)
  {
    size_t best = 0;
    for (size_t i = 1; i < line.size(); ++i)
    {
      if ((line[i] - p).squaredNorm() < (line[best] - p).squaredNorm())
      {
        best = i;
      }
    }
    return static_cast<double>(best);
  };
  vtkDataArray* segment = result.surface->GetCellData()->GetArray("Segment");
  ASSERT_NE(segment, nullptr);
  std::vector<double> sum(3, 0.0), count(3, 0.0);
  for (vtkIdType c = 0; c < result.surface->GetNumberOfCells(); c += 7)
  {
    const int k = static_cast<int>(segment->GetTuple1(c)) - 1;
    ASSERT_GE(k, 0);
    ASSERT_LT(k, 3);
    double p[3];
    result.surface->GetPoint(result.surface->GetCell(c)->GetPointId(0), p);
    sum[k] += arcIndex({p[0], p[1], p[2]});
    count[k] += 1.0;
  }
  const double a = sum[0] / count[0], b = sum[1] / count[1], c = sum[2] / count[2];
  EXPECT_TRUE((a < b && b < c) || (a > b && b > c)) << a << " " << b << " " << c;
  const bool forward = a < b;
  for (size_t g = 0; g < 2; ++g)
  {
    const auto& stretch = phantom.collapsed[forward ? g : 1 - g];
    const double length = (line[stretch[1]] - line[stretch[0]]).norm();
    EXPECT_NEAR(result.segments[g].gapToNext, length, 2.0 * spec.radius)
        << "gap " << g + 1 << ", collapsed over " << length << " mm";
  }
}

TEST(CTSegmentation, SeedChoosesTheComponentAndBadSeedsAreRefused)
{
  const phantoms::CTColonPhantom phantom = phantoms::ctColonPhantom(smallColon());
  ASSERT_FALSE(phantom.gasPocketCentres.empty());
  vtkNew<vtkMatrix4x4> ijkToRas;
  vtkSmartPointer<vtkImageData> image = toImageData(phantom.image, ijkToRas);
  SegmentationSettings settings = colonLumenSettings();
  settings.opening = SegmentationSettings::Opening::None;
  settings.component = SegmentationSettings::Component::Seed;
  const Eigen::Vector3d pocket = phantom.gasPocketCentres.front();
  settings.seedPoint = RasPoint{pocket.x(), pocket.y(), pocket.z()};
  const SegmentationResult bubble = segmentImage(image, ijkToRas, settings);
  // The gas pocket is a ball of the phantom's radius: its volume in voxels.
  const double r = phantom.gasPocketRadii.front();
  const double expected = 4.0 / 3.0 * M_PI * r * r * r / (0.78 * 0.78 * 0.8);
  EXPECT_NEAR(static_cast<double>(bubble.voxels), expected, 0.1 * expected);

  settings.seedPoint = RasPoint{1e4, 0.0, 0.0};
  EXPECT_NE(thrownMessage([&] { segmentImage(image, ijkToRas, settings); })
                .find("lies outside the image"),
            std::string::npos);
  const Eigen::Vector3d tissue =
      phantom.centreline[phantom.centreline.size() / 2] +
      Eigen::Vector3d(0, 0, 1)
              .cross(phantom.centreline[phantom.centreline.size() / 2 + 5] -
                     phantom.centreline[phantom.centreline.size() / 2])
              .normalized() *
          (phantom.radius + 5.0);
  settings.seedPoint = RasPoint{tissue.x(), tissue.y(), tissue.z()};
  EXPECT_NE(thrownMessage([&] { segmentImage(image, ijkToRas, settings); })
                .find("is not in the selected voxels"),
            std::string::npos);
}

TEST(CTSegmentation, BonePhantomIsClosedFilledAndOpenedAtItsEnds)
{
  phantoms::CTBoneSpec spec;
  spec.direction = tilted(false);
  const phantoms::CTBonePhantom phantom = phantoms::ctBonePhantom(spec);
  vtkNew<vtkMatrix4x4> ijkToRas;
  vtkSmartPointer<vtkImageData> image = toImageData(phantom.image, ijkToRas);
  const SegmentationResult result = segmentImage(image, ijkToRas, boneSettings());
  EXPECT_TRUE(tubeProblems(result.topology).empty()) << result.report();
  // The marrow (below the threshold) is inside: only the outer surface is extracted.
  double mean = 0.0;
  for (vtkIdType v = 0; v < result.surface->GetNumberOfPoints(); ++v)
  {
    double p[3];
    result.surface->GetPoint(v, p);
    mean += std::abs(phantom.surfaceDistance({p[0], p[1], p[2]}));
  }
  mean /= result.surface->GetNumberOfPoints();
  EXPECT_LT(mean, 0.5 * 0.5);
  // Opened near the two ends of its axis.
  for (const auto& centre : result.openingCentres)
  {
    const Eigen::Vector3d c(centre[0], centre[1], centre[2]);
    EXPECT_LT(std::min((c - phantom.axis.front()).norm(), (c - phantom.axis.back()).norm()),
              1.7 * spec.radius + 2.0);
  }
}

TEST(CTSegmentation, CandidateThresholdsAreReportedSideBySide)
{
  phantoms::CTBoneSpec spec;
  spec.size = {300, 110, 90};
  spec.length = 120.0;
  spec.radius = 6.0;
  spec.spacing = {0.5, 0.5, 0.6};
  const phantoms::CTBonePhantom phantom = phantoms::ctBonePhantom(spec);
  vtkNew<vtkMatrix4x4> ijkToRas;
  vtkSmartPointer<vtkImageData> image = toImageData(phantom.image, ijkToRas);
  const std::vector<double> lowers = {700, 900, 1100, 1300};
  const auto candidates = compareThresholds(image, ijkToRas, boneSettings(), lowers);
  ASSERT_EQ(candidates.size(), lowers.size());
  for (size_t c = 0; c < candidates.size(); ++c)
  {
    EXPECT_EQ(candidates[c].lower, lowers[c]);
    if (c > 0)
    {
      EXPECT_LE(candidates[c].result.selectedVoxels, candidates[c - 1].result.selectedVoxels);
    }
  }
  // The cortex (1200 HU) is found up to 1100 HU; at 1300 HU only noise is left.
  for (size_t c = 0; c < 3; ++c)
  {
    EXPECT_TRUE(candidates[c].problem.empty()) << lowers[c] << ": " << candidates[c].problem;
    EXPECT_TRUE(candidates[c].result.opened);
  }
  EXPECT_FALSE(candidates[3].problem.empty());
}

TEST(LabelMapSegmentation, NoiseBlobIsRemovedAndFormatsGiveTheSameSurface)
{
  vtkNew<vtkMatrix4x4> ijkToRas;
  vtkSmartPointer<vtkImageData> image = labelledBall(ijkToRas, true);
  SegmentationSettings settings = labelMapSettings({3});
  const SegmentationResult result = segmentImage(image, ijkToRas, settings);
  EXPECT_EQ(result.topology.componentCount, 1);
  EXPECT_EQ(result.topology.genus, 0);
  EXPECT_TRUE(result.topology.isClosed());
  // Every vertex is on the ball (radius 10 voxels), none near the blob.
  const double centre[4] = {18, 17, 15, 1};
  double c[4];
  ijkToRas->MultiplyPoint(centre, c);
  for (vtkIdType v = 0; v < result.surface->GetNumberOfPoints(); ++v)
  {
    double p[3];
    result.surface->GetPoint(v, p);
    const double r = std::sqrt(std::pow((p[0] - c[0]) / 0.9, 2) + std::pow((p[1] - c[1]) / 1.1, 2) +
                               std::pow((p[2] - c[2]) / 1.3, 2));
    ASSERT_NEAR(r, 10.0, 1.0);
  }
  // Outward normals under the mirroring placement: positive enclosed volume.
  const TriangleMesh mesh = toTriangleMesh(result.surface);
  EXPECT_GT(cappedSignedVolume(mesh, {}), 0.0);

  // Written as NRRD and as NIfTI and read back: the same surface.
  for (const std::string name : {"labels.nrrd", "labels.nii.gz", "labels.nii", "labels.mha"})
  {
    const std::string path = scratch(name);
    writeImage(image, ijkToRas, path);
    vtkNew<vtkMatrix4x4> readMatrix;
    ImageFileInfo info;
    vtkSmartPointer<vtkImageData> back = readImage(path, readMatrix, &info);
    EXPECT_EQ(info.componentType, "int16") << name;
    const SegmentationResult again = segmentImage(back, readMatrix, settings);
    ASSERT_EQ(again.surface->GetNumberOfPoints(), result.surface->GetNumberOfPoints()) << name;
    double worst = 0.0;
    for (vtkIdType v = 0; v < result.surface->GetNumberOfPoints(); ++v)
    {
      double a[3], b[3];
      result.surface->GetPoint(v, a);
      again.surface->GetPoint(v, b);
      worst =
          std::max({worst, std::abs(a[0] - b[0]), std::abs(a[1] - b[1]), std::abs(a[2] - b[2])});
    }
    EXPECT_LT(worst, 1e-4) << name;
    fs::remove(path);
  }
}

TEST(Segmentation, BadInputsAreRefusedWithClearMessages)
{
  vtkNew<vtkMatrix4x4> ijkToRas;
  vtkSmartPointer<vtkImageData> image = labelledBall(ijkToRas, false);
  SegmentationSettings threshold;
  threshold.lower = 100.0;
  EXPECT_NE(thrownMessage([&] { segmentImage(image, ijkToRas, threshold); })
                .find("no voxel has values >= 100 (the image holds values from 0 to 3)"),
            std::string::npos);
  EXPECT_NE(thrownMessage([&] { segmentImage(image, ijkToRas, labelMapSettings({7})); })
                .find("no voxel has label 7 (the labels present are 0, 3)"),
            std::string::npos);

  // Opening points far from the object (1000 mm; the ball is about 25 mm across) are refused
  // with the distance, not snapped to the nearest wall.
  SegmentationSettings far = labelMapSettings({3});
  far.opening = SegmentationSettings::Opening::Points;
  far.openingPoints =
      std::array<RasPoint, 2>{RasPoint{-4.2, 11.7, 49.5}, RasPoint{1000.0, 0.0, 0.0}};
  const std::string farMessage = thrownMessage([&] { segmentImage(image, ijkToRas, far); });
  EXPECT_NE(farMessage.find("opening point 2 (1000.0, 0.0, 0.0) RAS lies"), std::string::npos)
      << farMessage;
  EXPECT_NE(farMessage.find("farther than the surface's size"), std::string::npos) << farMessage;

  vtkNew<vtkImageData> flat;
  flat->SetDimensions(20, 20, 1);
  flat->AllocateScalars(VTK_SHORT, 1);
  EXPECT_NE(
      thrownMessage([&] { segmentImage(flat, ijkToRas, labelMapSettings({1})); }).find("2D image"),
      std::string::npos);

  const std::string garbage = scratch("garbage.nrrd");
  std::ofstream(garbage) << "not an image at all";
  vtkNew<vtkMatrix4x4> m;
  EXPECT_NE(thrownMessage([&] { readImage(garbage, m); }).find("'" + garbage + "'"),
            std::string::npos);
  fs::remove(garbage);
  EXPECT_NE(thrownMessage([&] { readImage(scratch("missing.nii.gz"), m); }).find("no such file"),
            std::string::npos);
  EXPECT_NE(
      thrownMessage([&] { writeImage(image, ijkToRas, scratch("labels.png")); }).find(".nrrd"),
      std::string::npos);
}

// NaN voxels (a float volume a tool wrote with holes) are never selected and are named: how many
// and where, in voxels and RAS (the corners computed by hand from the placement). An image of
// NaN only is refused as such, not as "values from inf to -inf".
TEST(Segmentation, VoxelsThatAreNotNumbersAreCountedAndPlaced)
{
  vtkNew<vtkMatrix4x4> ijkToRas;
  vtkSmartPointer<vtkImageData> labels = labelledBall(ijkToRas, false);
  vtkNew<vtkImageData> image;
  image->SetDimensions(labels->GetDimensions());
  image->AllocateScalars(VTK_FLOAT, 1);
  auto* v = static_cast<float*>(image->GetScalarPointer());
  const auto* l = static_cast<const short*>(labels->GetScalarPointer());
  for (vtkIdType n = 0; n < labels->GetNumberOfPoints(); ++n)
  {
    v[n] = l[n] ? 300.0f : -50.0f;
  }
  const auto at = [&](int i, int j, int k) -> float& { return v[i + 40 * (j + 36 * k)]; };
  at(18, 17, 15) = std::nanf("");
  at(20, 17, 15) = std::numeric_limits<float>::infinity();
  at(2, 3, 4) = std::nanf("");
  SegmentationSettings threshold;
  threshold.lower = 100.0;
  threshold.opening = SegmentationSettings::Opening::None;
  const SegmentationResult result = segmentImage(image, ijkToRas, threshold);
  EXPECT_EQ(result.nonFiniteVoxels, 3u);
  ASSERT_EQ(result.warnings.size(), 1u);
  // x = -0.9 i + 12, y = 1.1 j - 7, z = 1.3 k + 30.
  EXPECT_NE(result.warnings[0].find("3 voxels are not a number (NaN or infinite)"),
            std::string::npos)
      << result.warnings[0];
  EXPECT_NE(result.warnings[0].find("within voxels (2, 3, 4) to (20, 17, 15), (10.2, -3.7, 35.2) "
                                    "to (-6.0, 11.7, 49.5) RAS"),
            std::string::npos)
      << result.warnings[0];
  EXPECT_NE(result.report().find("warning: 3 voxels"), std::string::npos);
  EXPECT_EQ(result.topology.componentCount, 1);

  for (vtkIdType n = 0; n < image->GetNumberOfPoints(); ++n)
  {
    v[n] = std::nanf("");
  }
  const std::string message = thrownMessage([&] { segmentImage(image, ijkToRas, threshold); });
  EXPECT_NE(message.find("every voxel of the image is not a number"), std::string::npos) << message;
  EXPECT_EQ(message.find("from inf"), std::string::npos) << message;
}

TEST(Segmentation, AHandleIsLocatedAndOpeningIsRefused)
{
  // A ring-shaped lumen (a torus of air) cannot be opened into a tube as it is: refused with
  // the repair off, cut where it is narrowest and opened with it on.
  vtkNew<vtkImageData> image;
  image->SetDimensions(48, 48, 20);
  image->AllocateScalars(VTK_SHORT, 1);
  auto* v = static_cast<short*>(image->GetScalarPointer());
  for (int k = 0; k < 20; ++k)
    for (int j = 0; j < 48; ++j)
      for (int i = 0; i < 48; ++i)
      {
        const double ring = std::hypot(std::hypot(i - 23.5, j - 23.5) - 14.0, k - 9.5);
        v[i + 48 * (j + 48 * k)] = ring < 5.0 ? 1 : 0;
      }
  vtkNew<vtkMatrix4x4> identity;
  SegmentationSettings settings = labelMapSettings({1});
  settings.opening = SegmentationSettings::Opening::PrincipalAxis;
  settings.repairHandles = false;
  const std::string message = thrownMessage([&] { segmentImage(image, identity, settings); });
  EXPECT_NE(message.find("1 handle"), std::string::npos) << message;
  EXPECT_NE(message.find("near ("), std::string::npos) << message;
  settings.repairHandles = true;
  const SegmentationResult repaired = segmentImage(image, identity, settings);
  EXPECT_NE(repaired.repair.find("repaired genus 1"), std::string::npos) << repaired.repair;
  EXPECT_TRUE(repaired.opened);
  EXPECT_EQ(repaired.topology.genus, 0);
  EXPECT_EQ(repaired.topology.boundaryLoopSizes.size(), 2u);
  settings.opening = SegmentationSettings::Opening::None;
  const SegmentationResult closed = segmentImage(image, identity, settings);
  ASSERT_EQ(closed.handles.size(), 1u);
  EXPECT_NE(closed.report().find("1 handle: near"), std::string::npos);
  const Eigen::Vector3d p = closed.handles[0].location;
  EXPECT_NEAR(std::hypot(std::hypot(p.x() - 23.5, p.y() - 23.5) - 14.0, p.z() - 9.5), 5.0, 1.0);
}

TEST(RealData, AbdomenLabelsGiveAManifoldColonSurface)
{
  const std::string path = std::string(TUBULAR_REAL_DATA_DIR) + "/abdomen-ct-small-labels.nii.gz";
  if (!fs::exists(path))
  {
    GTEST_SKIP() << path << " is absent";
  }
  vtkNew<vtkMatrix4x4> ijkToRas;
  ImageFileInfo info;
  vtkSmartPointer<vtkImageData> labels = readImage(path, ijkToRas, &info);
  EXPECT_EQ(info.format, "NIfTI");
  const SegmentationResult result = segmentImage(labels, ijkToRas, labelMapSettings({20}));
  std::cout << info.description << "\n" << result.report();
  EXPECT_EQ(result.selectedVoxels, 12993u);
  EXPECT_TRUE(result.topology.isCleanManifold());
  EXPECT_TRUE(result.topology.isClosed());
}

TEST(RealData, AbdomenCTKeepsItsHounsfieldRange)
{
  const std::string path = std::string(TUBULAR_REAL_DATA_DIR) + "/abdomen-ct-small.nii.gz";
  if (!fs::exists(path))
  {
    GTEST_SKIP() << path << " is absent";
  }
  vtkNew<vtkMatrix4x4> ijkToRas;
  ImageFileInfo info;
  vtkSmartPointer<vtkImageData> ct = readImage(path, ijkToRas, &info);
  int dims[3];
  ct->GetDimensions(dims);
  EXPECT_EQ(dims[0], 122);
  EXPECT_EQ(dims[1], 101);
  EXPECT_EQ(dims[2], 30);
  EXPECT_EQ(info.componentType, "int16");
  double range[2];
  ct->GetScalarRange(range);
  EXPECT_EQ(range[0], -1100.0);
  EXPECT_EQ(range[1], 1207.0);
  for (int c = 0; c < 3; ++c)
  {
    EXPECT_NEAR(std::hypot(ijkToRas->GetElement(0, c), ijkToRas->GetElement(1, c),
                           ijkToRas->GetElement(2, c)),
                3.0, 1e-3);
  }
}

TEST(RealData, DicomSliceReads)
{
  const std::string path = std::string(TUBULAR_REAL_DATA_DIR) + "/ct-slice.dcm";
  if (!fs::exists(path))
  {
    GTEST_SKIP() << path << " is absent";
  }
  vtkNew<vtkMatrix4x4> ijkToRas;
  ImageFileInfo info;
  vtkSmartPointer<vtkImageData> slice = readImage(path, ijkToRas, &info);
  EXPECT_EQ(info.format, "DICOM");
  EXPECT_EQ(info.fileDimension, 2);
  int dims[3];
  slice->GetDimensions(dims);
  EXPECT_EQ(dims[0], 128);
  EXPECT_EQ(dims[1], 128);
  EXPECT_EQ(dims[2], 1);
  // A single slice is refused by segmentation as a 2D image.
  EXPECT_NE(
      thrownMessage([&] { segmentImage(slice, ijkToRas, labelMapSettings({1})); }).find("2D image"),
      std::string::npos);
}

TEST(SegmentationLogic, WorksOnSceneNodesAndLeavesTheOutputAloneOnFailure)
{
  vtkNew<vtkTubularScene> scene;
  vtkNew<vtkMatrix4x4> ijkToRas;
  vtkNew<vtkTubularLabelMapNode> labels;
  labels->SetName("ball labels");
  labels->SetAndObserveImageData(labelledBall(ijkToRas, true));
  labels->SetIJKToRASMatrix(ijkToRas);
  scene->AddNode(labels);
  vtkNew<vtkTubularSegmentationLogic> logic;
  vtkNew<vtkTubularModelNode> output;
  scene->AddNode(output);

  // A label map without label values is refused (it would otherwise select every voxel).
  EXPECT_FALSE(logic->Segment(labels, nullptr, output));
  EXPECT_NE(std::string(logic->GetErrorMessage()).find("'ball labels'"), std::string::npos);
  EXPECT_NE(std::string(logic->GetErrorMessage()).find("needs the label values"),
            std::string::npos);
  EXPECT_EQ(output->GetPolyData(), nullptr);

  vtkNew<vtkTubularParameterNode> parameters;
  parameters->SetParameter(vtkTubularSegmentationLogic::LabelsParameter, "3");
  int progressEvents = 0;
  vtkNew<vtkCallbackCommand> counter;
  counter->SetClientData(&progressEvents);
  counter->SetCallback([](vtkObject*, unsigned long, void* client, void*)
                       { ++*static_cast<int*>(client); });
  logic->AddObserver(vtkCommand::ProgressEvent, counter);
  ASSERT_TRUE(logic->Segment(labels, parameters, output)) << logic->GetErrorMessage();
  EXPECT_GT(progressEvents, 5);
  EXPECT_EQ(logic->GetGenus(), 0);
  EXPECT_EQ(logic->GetNumberOfComponents(), 1);
  EXPECT_EQ(logic->GetNumberOfBoundaries(), 0);
  EXPECT_EQ(logic->GetNumberOfTriangles(), output->GetPolyData()->GetNumberOfPolys());
  EXPECT_STREQ(output->GetNodeReferenceID("source"), labels->GetID());
  EXPECT_NE(std::string(logic->GetReport()).find("keep largest component"), std::string::npos);

  // Bad settings are refused by name, and the previous output stays.
  vtkPolyData* before = output->GetPolyData();
  parameters->SetParameter(vtkTubularSegmentationLogic::ComponentParameter, "biggest");
  EXPECT_FALSE(logic->Segment(labels, parameters, output));
  EXPECT_NE(std::string(logic->GetErrorMessage()).find("Component"), std::string::npos);
  EXPECT_EQ(output->GetPolyData(), before);

  // Every setting has a default; a preset fills them without overwriting what is set.
  vtkNew<vtkTubularParameterNode> defaults;
  defaults->SetParameter(vtkTubularSegmentationLogic::SmoothingParameter, "0.5");
  logic->SetDefaultParameters(defaults, "bone");
  EXPECT_STREQ(defaults->GetParameter(vtkTubularSegmentationLogic::SmoothingParameter), "0.5");
  EXPECT_STREQ(defaults->GetParameter(vtkTubularSegmentationLogic::LowerThresholdParameter), "700");
  EXPECT_STREQ(defaults->GetParameter(vtkTubularSegmentationLogic::ClosingIterationsParameter),
               "10");
  EXPECT_STREQ(defaults->GetParameter(vtkTubularSegmentationLogic::OpeningParameter), "axis");
  // A bone has no tagged fluid to cleanse and no segments; handles are repaired.
  EXPECT_STREQ(defaults->GetParameter(vtkTubularSegmentationLogic::TaggedFluidParameter), "none");
  EXPECT_STREQ(defaults->GetParameter(vtkTubularSegmentationLogic::SegmentMinimumVolumeParameter),
               "0");
  EXPECT_STREQ(defaults->GetParameter(vtkTubularSegmentationLogic::RepairHandlesParameter), "true");
  EXPECT_EQ(defaults->GetParameterNames().size(), 19u);
}

TEST(SegmentationLogic, ComparesThresholdsIntoModelsAndATable)
{
  phantoms::CTBoneSpec spec;
  spec.size = {300, 110, 90};
  spec.length = 120.0;
  spec.radius = 6.0;
  const phantoms::CTBonePhantom phantom = phantoms::ctBonePhantom(spec);
  vtkNew<vtkTubularScene> scene;
  vtkNew<vtkTubularVolumeNode> ct;
  ct->SetName("bone");
  vtkNew<vtkMatrix4x4> ijkToRas;
  ct->SetAndObserveImageData(toImageData(phantom.image, ijkToRas));
  ct->SetIJKToRASMatrix(ijkToRas);
  scene->AddNode(ct);
  vtkNew<vtkTubularParameterNode> parameters;
  parameters->SetParameter(vtkTubularSegmentationLogic::PresetParameter, "bone");
  vtkNew<vtkTubularTableNode> table;
  vtkNew<vtkTubularSegmentationLogic> logic;
  const int nodesBefore = scene->GetNumberOfNodes();
  ASSERT_TRUE(logic->CompareThresholds(ct, parameters, "800,1250,1400", scene, table))
      << logic->GetErrorMessage();
  vtkTable* rows = table->GetTable();
  ASSERT_EQ(rows->GetNumberOfRows(), 3);
  for (const char* column : {"threshold", "selected voxels", "components", "surface voxels",
                             "triangles", "genus", "boundaries", "valid tube", "model", "problem"})
  {
    EXPECT_NE(rows->GetColumnByName(column), nullptr) << column;
  }
  EXPECT_EQ(rows->GetValueByName(0, "valid tube").ToInt(), 1);
  // 1250 HU lies inside the cortex's noise band, 1400 above every voxel: neither is a tube.
  EXPECT_EQ(rows->GetValueByName(1, "valid tube").ToInt(), 0);
  EXPECT_FALSE(rows->GetValueByName(1, "problem").ToString().empty());
  EXPECT_EQ(rows->GetValueByName(2, "valid tube").ToInt(), 0);
  EXPECT_NE(rows->GetValueByName(2, "problem").ToString().find("no voxel has values >= 1400"),
            std::string::npos);
  // One model per candidate that gave a surface, named after the volume and the threshold.
  const std::string id = rows->GetValueByName(0, "model").ToString();
  auto* model = vtkTubularModelNode::SafeDownCast(scene->GetNodeByID(id.c_str()));
  ASSERT_NE(model, nullptr);
  EXPECT_STREQ(model->GetName(), "bone 800");
  EXPECT_STREQ(model->GetNodeReferenceID("source"), ct->GetID());
  EXPECT_GE(scene->GetNumberOfNodes(), nodesBefore + 1);
  EXPECT_NE(std::string(logic->GetReport()).find("valid tube"), std::string::npos);
}
