#include "IO/ImageConversion.h"
#include "IO/MarkupsIO.h"
#include "IO/MeshConversion.h"
#include "IO/MeshIO.h"
#include "Mesh/MeshConnectivity.h"
#include "Mesh/MeshGeometry.h"
#include "Mesh/MeshTopology.h"
#include "Mesh/TriangleTree.h"
#include "Parameterization/CylindricalMap.h"
#include "Phantoms/CTPhantoms.h"
#include "Phantoms/DefectPhantoms.h"
#include "Phantoms/TubePhantoms.h"
#include "RunProcess.h"
#include "Scene/ArrayNames.h"
#include "Scene/FlatModel.h"
#include "Scene/vtkTubularMarkupsNode.h"
#include "Scene/vtkTubularModelNode.h"
#include "Scene/vtkTubularParameterNode.h"
#include "Segmentation/SegmentationPipeline.h"
#include "Unfolding/FlatNavigation.h"
#include "vtkVirtualDissectionLogic.h"

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkIdList.h>
#include <vtkImageData.h>
#include <vtkIntArray.h>
#include <vtkMatrix4x4.h>
#include <vtkPNGReader.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

using namespace tubular;

namespace
{

std::string scratch(const std::string& name)
{
  return ::testing::TempDir() + "vd-" + std::to_string(::getpid()) + "-" + name;
}

const phantoms::ColonPhantom& colon()
{
  static const phantoms::ColonPhantom phantom = []
  {
    phantoms::ColonSpec spec;
    spec.vertexCount = 30000;
    return phantoms::colonPhantom(spec);
  }();
  return phantom;
}

// The colon phantom as a model with its polyp labels as a cell array.
vtkSmartPointer<vtkPolyData> colonModel()
{
  vtkSmartPointer<vtkPolyData> model = toPolyData(colon().mesh);
  vtkNew<vtkIntArray> labels;
  labels->SetName("PolypLabel");
  for (int label : colon().polypLabel)
  {
    labels->InsertNextValue(label);
  }
  model->GetCellData()->AddArray(labels);
  return model;
}

struct Dissection
{
  vtkNew<vtkVirtualDissectionLogic> logic;
  vtkNew<vtkTubularModelNode> input, flat, centrelineModel;
  vtkNew<vtkTubularMarkupsNode> centreline;
  vtkNew<vtkTubularParameterNode> parameters;

  explicit Dissection(vtkPolyData* model)
  {
    input->SetName("colon");
    input->SetAndObservePolyData(model);
    logic->SetDefaultParameters(parameters);
  }

  // The outputs hold the results of an earlier run, which a refused run must leave alone.
  struct Earlier
  {
    vtkSmartPointer<vtkPolyData> flat, line;
    vtkMTimeType flatTime = 0, lineTime = 0, centrelineTime = 0;
  };
  Earlier fillOutputs()
  {
    Earlier earlier;
    earlier.flat = toPolyData(phantoms::openCylinder(1.0, 1.0, 8, 3));
    earlier.line = toPolyData(phantoms::openCylinder(2.0, 1.0, 8, 3));
    flat->SetAndObservePolyData(earlier.flat);
    centrelineModel->SetAndObservePolyData(earlier.line);
    centreline->SetMarkupType("Curve");
    centreline->AddControlPoint(1.0, 2.0, 3.0, "earlier");
    earlier.flatTime = earlier.flat->GetMTime();
    earlier.lineTime = earlier.line->GetMTime();
    earlier.centrelineTime = centreline->GetMTime();
    return earlier;
  }
  void expectOutputsUntouched(const Earlier& earlier) const
  {
    EXPECT_EQ(flat->GetPolyData(), earlier.flat.Get());
    EXPECT_EQ(earlier.flat->GetMTime(), earlier.flatTime);
    EXPECT_EQ(centrelineModel->GetPolyData(), earlier.line.Get());
    EXPECT_EQ(earlier.line->GetMTime(), earlier.lineTime);
    EXPECT_EQ(centreline->GetMTime(), earlier.centrelineTime);
    ASSERT_EQ(centreline->GetNumberOfControlPoints(), 1);
    EXPECT_STREQ(centreline->GetNthControlPointLabel(0), "earlier");
  }
};

double brightness(vtkImageData* image, const Eigen::Vector2i& pixel)
{
  int dims[3];
  image->GetDimensions(dims);
  // PNG rows run top to bottom; vtkImageData rows bottom to top.
  const int x = std::clamp(pixel.x(), 0, dims[0] - 1),
            y = std::clamp(dims[1] - 1 - pixel.y(), 0, dims[1] - 1);
  const auto* p = static_cast<unsigned char*>(image->GetScalarPointer(x, y, 0));
  return p[0] + p[1] + p[2];
}

} // namespace

TEST(VirtualDissectionLogic, RefusesAModelWithoutCoordinatesWhenNoMethodIsChosen)
{
  Dissection d(toPolyData(phantoms::openCylinder(2.0, 10.0, 24, 20)));
  const auto earlier = d.fillOutputs();
  d.parameters->SetParameter(vtkVirtualDissectionLogic::MethodParameter, "none");
  EXPECT_FALSE(d.logic->Unfold(d.input, d.parameters, d.flat, d.centreline, d.centrelineModel));
  EXPECT_EQ(std::string(d.logic->GetErrorMessage()),
            "VirtualDissection: input 'colon': the model has no cylindrical coordinates (point "
            "array CylindricalCoordinates), and no parameterization method was chosen");
  d.expectOutputsUntouched(earlier);
}

TEST(VirtualDissectionLogic, RefusesASurfaceWithThreeBoundaries)
{
  Dissection d(toPolyData(phantoms::cylinderWithSideHole()));
  const auto earlier = d.fillOutputs();
  EXPECT_FALSE(d.logic->Unfold(d.input, d.parameters, d.flat, d.centreline, d.centrelineModel));
  EXPECT_NE(std::string(d.logic->GetErrorMessage()).find("3 boundary loops (16, 16, 6 edges)"),
            std::string::npos);
  d.expectOutputsUntouched(earlier);
}

TEST(VirtualDissectionLogic, AColonWithTouchingFoldsIsRepairedUnlessTheRepairIsOff)
{
  // Folds that touch make a handle: refused with the repair off (saying where), unfolded with
  // it on, and the flat model says what was repaired.
  phantoms::ColonSpec spec;
  spec.vertexCount = 12000;
  std::array<Eigen::Vector3d, 2> ends;
  const TriangleMesh colon = phantoms::colonWithTouchingFolds(spec, false, 0.3, &ends);
  Dissection d(toPolyData(colon));
  const auto earlier = d.fillOutputs();
  d.parameters->SetParameter(vtkVirtualDissectionLogic::RepairParameter, "false");
  EXPECT_FALSE(d.logic->Unfold(d.input, d.parameters, d.flat, d.centreline, d.centrelineModel));
  const std::string refusal = d.logic->GetErrorMessage();
  EXPECT_NE(refusal.find("genus 1 (1 handle)"), std::string::npos) << refusal;
  EXPECT_NE(refusal.find("handles near ("), std::string::npos) << refusal;
  d.expectOutputsUntouched(earlier);

  d.parameters->SetParameter(vtkVirtualDissectionLogic::RepairParameter, "true");
  ASSERT_TRUE(d.logic->Unfold(d.input, d.parameters, d.flat, d.centreline, d.centrelineModel))
      << d.logic->GetErrorMessage();
  EXPECT_TRUE(d.logic->GetRepaired());
  EXPECT_NE(std::string(d.logic->GetRepairDefect()).find("genus 1 (1 handle) (handle near ("),
            std::string::npos);
  EXPECT_LT(d.logic->GetRepairMeanDistance(), 0.5);
  EXPECT_NE(std::string(d.logic->GetReport()).find("Surface repaired genus 1"), std::string::npos)
      << d.logic->GetReport();
  // Every flat vertex stands for a surface point of the input (exact away from the bridge).
  vtkDataArray* positions =
      d.flat->GetPolyData()->GetPointData()->GetArray(arrays::SurfacePosition);
  ASSERT_NE(positions, nullptr);
  const TriangleTree tree(colon.V, colon.F);
  int far = 0;
  for (vtkIdType i = 0; i < positions->GetNumberOfTuples(); ++i)
  {
    double p[3];
    positions->GetTuple(i, p);
    const Eigen::Vector3d x(p[0], p[1], p[2]);
    const Eigen::Vector3d ab = ends[1] - ends[0];
    const double t = std::clamp((x - ends[0]).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    if ((x - (ends[0] + t * ab)).norm() > 10.0)
    {
      EXPECT_LT(tree.closestPoint(x).distance, 1e-6) << i;
      ++far;
    }
  }
  EXPECT_GT(far, 1000);
}

TEST(VirtualDissectionLogic, AClosedColonWithAHandleUnfoldsWhenAskedToBeOpenedAtItsEnds)
{
  phantoms::ColonSpec spec;
  spec.vertexCount = 12000;
  const TriangleMesh open = phantoms::colonPhantom(spec).mesh;
  const auto loops = boundaryLoops(open, buildConnectivity(open));
  ASSERT_EQ(loops.size(), 2u);
  Dissection d(toPolyData(phantoms::colonWithTouchingFolds(spec, true, 0.3)));
  // Not asked to open it: refused, pointing to the setting.
  EXPECT_FALSE(d.logic->Unfold(d.input, d.parameters, d.flat, d.centreline, d.centrelineModel));
  EXPECT_NE(std::string(d.logic->GetErrorMessage()).find("--openEnds"), std::string::npos)
      << d.logic->GetErrorMessage();
  std::ostringstream points;
  for (const auto& loop : loops)
  {
    const Eigen::Vector3d c = loopCentroid(open, loop);
    points << (points.tellp() > 0 ? "," : "") << c.x() << "," << c.y() << "," << c.z();
  }
  d.parameters->SetParameter(vtkVirtualDissectionLogic::OpenEndsParameter, "true");
  d.parameters->SetParameter(vtkVirtualDissectionLogic::OpeningPointsParameter,
                             points.str().c_str());
  ASSERT_TRUE(d.logic->Unfold(d.input, d.parameters, d.flat, d.centreline, d.centrelineModel))
      << d.logic->GetErrorMessage();
  EXPECT_TRUE(d.logic->GetRepaired());
  // The centreline runs from one given end to the other.
  ASSERT_GT(d.centreline->GetNumberOfControlPoints(), 2);
  double first[3], last[3];
  d.centreline->GetNthControlPointPosition(0, first);
  d.centreline->GetNthControlPointPosition(d.centreline->GetNumberOfControlPoints() - 1, last);
  const auto nearestEnd = [&](const double p[3])
  {
    const Eigen::Vector3d x(p[0], p[1], p[2]);
    return std::min((x - loopCentroid(open, loops[0])).norm(),
                    (x - loopCentroid(open, loops[1])).norm());
  };
  EXPECT_LT(nearestEnd(first), 15.0);
  EXPECT_LT(nearestEnd(last), 15.0);
}

namespace
{
// The CT phantom collapsed in two places (over 18 and 21 mm), segmented into three segments in
// colon order.
struct CollapsedColon
{
  phantoms::CTColonSpec spec;
  phantoms::CTColonPhantom phantom;
  SegmentationResult segmented;
};

const CollapsedColon& collapsedColon()
{
  static const CollapsedColon colon = []
  {
    CollapsedColon c;
    phantoms::CTColonSpec& spec = c.spec;
    spec.size = {200, 200, 180};
    spec.colonLength = 300.0;
    spec.radius = 7.0;
    spec.folds = false;
    spec.polyps = 0;
    spec.collapsed = {{0.3, 0.36}, {0.62, 0.69}};
    c.phantom = phantoms::ctColonPhantom(spec);
    vtkNew<vtkMatrix4x4> ijkToRas;
    vtkSmartPointer<vtkImageData> image = toImageData(c.phantom.image, ijkToRas);
    SegmentationSettings settings = colonLumenSettings();
    settings.segmentMinimumVolume = 3000.0;
    c.segmented = segmentImage(image, ijkToRas, settings);
    return c;
  }();
  return colon;
}
} // namespace

TEST(VirtualDissectionLogic, ASegmentOfACollapsedColonIsUnfoldedOnItsOwn)
{
  const SegmentationResult& segmented = collapsedColon().segmented;
  ASSERT_EQ(segmented.segments.size(), 3u);

  Dissection d(segmented.surface);
  d.parameters->SetParameter(vtkVirtualDissectionLogic::SegmentParameter, "4");
  EXPECT_FALSE(d.logic->Unfold(d.input, d.parameters, d.flat, d.centreline, d.centrelineModel));
  EXPECT_NE(std::string(d.logic->GetErrorMessage()).find("segments 1 to 3"), std::string::npos)
      << d.logic->GetErrorMessage();

  d.parameters->SetParameter(vtkVirtualDissectionLogic::SegmentParameter, "2");
  ASSERT_TRUE(d.logic->Unfold(d.input, d.parameters, d.flat, d.centreline, d.centrelineModel))
      << d.logic->GetErrorMessage();
  // Every flat vertex stands for a point of segment 2, and the centreline runs between its ends.
  const TriangleMesh second = toTriangleMesh(segmentOf(segmented.surface, 2));
  const TriangleMesh others[2] = {toTriangleMesh(segmentOf(segmented.surface, 1)),
                                  toTriangleMesh(segmentOf(segmented.surface, 3))};
  const TriangleTree tree(second.V, second.F);
  const TriangleTree otherTrees[2] = {TriangleTree(others[0].V, others[0].F),
                                      TriangleTree(others[1].V, others[1].F)};
  vtkDataArray* positions =
      d.flat->GetPolyData()->GetPointData()->GetArray(arrays::SurfacePosition);
  ASSERT_NE(positions, nullptr);
  for (vtkIdType i = 0; i < positions->GetNumberOfTuples(); i += 11)
  {
    double p[3];
    positions->GetTuple(i, p);
    const Eigen::Vector3d x(p[0], p[1], p[2]);
    EXPECT_LT(tree.closestPoint(x).distance, 1e-6) << i;
    EXPECT_GT(
        std::min(otherTrees[0].closestPoint(x).distance, otherTrees[1].closestPoint(x).distance),
        5.0)
        << i;
  }
}

TEST(VirtualDissectionLogic, ACollapsedColonIsShownAsOneStripPerSegmentInColonOrder)
{
  const CollapsedColon& colon = collapsedColon();
  const SegmentationResult& segmented = colon.segmented;
  ASSERT_EQ(segmented.segments.size(), 3u);
  Dissection d(segmented.surface);
  d.parameters->SetParameter(vtkVirtualDissectionLogic::MillimetresParameter, "true");
  ASSERT_TRUE(d.logic->Unfold(d.input, d.parameters, d.flat, d.centreline, d.centrelineModel))
      << d.logic->GetErrorMessage();
  std::printf("%s", d.logic->GetReport());
  EXPECT_EQ(d.logic->GetSegmentCount(), 3);
  vtkPolyData* flat = d.flat->GetPolyData();
  const std::vector<FlatStrip> strips = readFlatStrips(flat);
  ASSERT_EQ(strips.size(), 3u);

  TriangleMesh segment[3];
  std::vector<TriangleTree> trees;
  for (int k = 0; k < 3; ++k)
  {
    segment[k] = toTriangleMesh(segmentOf(segmented.surface, k + 1));
    trees.emplace_back(segment[k].V, segment[k].F);
  }
  vtkDataArray* positions = flat->GetPointData()->GetArray(arrays::SurfacePosition);
  vtkDataArray* strip = flat->GetCellData()->GetArray(arrays::Strip);
  ASSERT_NE(strip, nullptr);
  const TriangleMesh plane = toTriangleMesh(flat);
  std::vector<double> flatArea(3, 0.0);
  for (int f = 0; f < plane.faceCount(); ++f)
  {
    const int k = static_cast<int>(strip->GetTuple1(f)) - 1;
    ASSERT_GE(k, 0);
    ASSERT_LT(k, 3);
    const Eigen::Vector3d a = plane.V.row(plane.F(f, 0)), b = plane.V.row(plane.F(f, 1)),
                          c = plane.V.row(plane.F(f, 2));
    flatArea[k] += 0.5 * (b - a).cross(c - a).norm();
    if (f % 13 == 0)
    {
      // The face's surface points lie on its strip's segment, not on another.
      double p[3];
      positions->GetTuple(plane.F(f, 0), p);
      EXPECT_LT(trees[k].closestPoint(Eigen::Vector3d(p[0], p[1], p[2])).distance, 1e-6) << f;
    }
  }
  for (int k = 0; k < 3; ++k)
  {
    // In colon order from left to right, each in millimetres: a strip's area is its segment's.
    EXPECT_EQ(strips[k].segment, k + 1);
    if (k > 0)
    {
      EXPECT_GT(strips[k].offset.x(), strips[k - 1].offset.x() + strips[k - 1].scale * kTwoPi);
    }
    EXPECT_NEAR(flatArea[k], surfaceArea(segment[k]), 1e-5 * surfaceArea(segment[k])) << k;
  }

  // Each segment's first end faces the segment before it: its centreline runs from the
  // segmentation's first opening to its second (found independently, from the mask).
  for (int k = 0; k < 3; ++k)
  {
    double first[3], last[3];
    d.centreline->GetNthControlPointPosition(strips[k].centrelineFirst, first);
    d.centreline->GetNthControlPointPosition(
        strips[k].centrelineFirst + strips[k].centrelineCount - 1, last);
    const auto& ends = segmented.segments[k].ends;
    const auto distance = [](const double* a, const RasPoint& b)
    {
      return std::sqrt(std::pow(a[0] - b[0], 2) + std::pow(a[1] - b[1], 2) +
                       std::pow(a[2] - b[2], 2));
    };
    EXPECT_LT(distance(first, ends[0]), 0.5 * colon.spec.radius) << "segment " << k + 1;
    EXPECT_LT(distance(last, ends[1]), 0.5 * colon.spec.radius) << "segment " << k + 1;
  }
  // The gaps: the collapsed stretches (18 and 21 mm of the phantom's centreline, in the
  // order the segments run) plus what the openings took off the ends.
  std::vector<double> gaps;
  std::istringstream text(d.logic->GetSegmentGaps());
  for (std::string item; std::getline(text, item, ',');)
  {
    gaps.push_back(std::stod(item));
  }
  ASSERT_EQ(gaps.size(), 2u) << d.logic->GetSegmentGaps();
  const auto& line = colon.phantom.centreline;
  const auto nearestIndex = [&](const RasPoint& p)
  {
    size_t best = 0;
    for (size_t i = 1; i < line.size(); ++i)
    {
      if ((line[i] - Eigen::Vector3d(p[0], p[1], p[2])).squaredNorm() <
          (line[best] - Eigen::Vector3d(p[0], p[1], p[2])).squaredNorm())
      {
        best = i;
      }
    }
    return best;
  };
  const bool forward =
      nearestIndex(segmented.segments[0].ends[0]) < nearestIndex(segmented.segments[2].ends[0]);
  for (size_t g = 0; g < 2; ++g)
  {
    const auto& stretch = colon.phantom.collapsed[forward ? g : 1 - g];
    const double collapsed = (line[stretch[1]] - line[stretch[0]]).norm();
    EXPECT_GT(gaps[g], collapsed) << g;
    EXPECT_LT(gaps[g], collapsed + 2.0 * colon.spec.radius) << g;
    EXPECT_NEAR(gaps[g], segmented.segments[g].gapToNext, 1.0) << g;
  }

  // Navigation in each strip: its middle is a point of its segment, seen from its centreline,
  // and that point brings the flat view back to the same strip and place.
  const double scale = d.logic->GetFlatScale(d.flat);
  for (int k = 0; k < 3; ++k)
  {
    const FlatStrip& s = strips[k];
    const Eigen::Vector2d middle =
        s.offset + s.scale * Eigen::Vector2d(0.37 * kTwoPi, 0.5 * (s.to - s.from));
    ASSERT_TRUE(d.logic->QueryParameter(d.flat, d.centreline, middle.x(), middle.y()))
        << d.logic->GetErrorMessage();
    EXPECT_EQ(d.logic->GetStrip(), k);
    EXPECT_EQ(d.logic->GetSegment(), k + 1);
    double point[3], centre[3], local[2];
    d.logic->GetSurfacePoint(point);
    d.logic->GetCentrelinePoint(centre);
    d.logic->GetStripParameter(local);
    EXPECT_NEAR(local[0], 0.37 * kTwoPi, 1e-6);
    EXPECT_NEAR(local[1], 0.5 * (s.from + s.to), 1e-6);
    const Eigen::Vector3d x(point[0], point[1], point[2]);
    EXPECT_LT(trees[k].closestPoint(x).distance, 1e-6);
    EXPECT_GT(std::min(trees[(k + 1) % 3].closestPoint(x).distance,
                       trees[(k + 2) % 3].closestPoint(x).distance),
              5.0);
    const double radius = (x - Eigen::Vector3d(centre[0], centre[1], centre[2])).norm();
    EXPECT_NEAR(radius, colon.spec.radius, 0.25 * colon.spec.radius) << "strip " << k;
    EXPECT_FALSE(d.logic->GetCameraFallback());
    ASSERT_TRUE(d.logic->QueryPoint(d.flat, d.centreline, 900, 0, point));
    EXPECT_EQ(d.logic->GetStrip(), k);
    double back[2];
    d.logic->GetParameter(back);
    EXPECT_LT((Eigen::Vector2d(back[0], back[1]) - middle).norm(), 1e-3 * s.scale * kTwoPi);
  }
  // Between two strips there is no wall.
  const double between =
      0.5 * (strips[0].offset.x() + strips[0].scale * kTwoPi + strips[1].offset.x());
  EXPECT_FALSE(d.logic->QueryParameter(d.flat, d.centreline, between, 1.0));
  EXPECT_GT(scale, 1.0); // millimetres

  // The centreline model: one polyline per segment, not a line across the gaps.
  EXPECT_EQ(d.centrelineModel->GetPolyData()->GetNumberOfLines(), 3);
}

TEST(VirtualDissectionLogic, ALongColonIsLaidOutInOverlappingStripsOfEqualLength)
{
  Dissection d(colonModel());
  d.parameters->SetParameter(vtkVirtualDissectionLogic::StripsParameter, "3");
  d.parameters->SetParameter(vtkVirtualDissectionLogic::StripOverlapParameter, "15");
  ASSERT_TRUE(d.logic->Unfold(d.input, d.parameters, d.flat, d.centreline, d.centrelineModel))
      << d.logic->GetErrorMessage();
  EXPECT_NE(std::string(d.logic->GetReport()).find("3 strips"), std::string::npos)
      << d.logic->GetReport();
  vtkPolyData* flat = d.flat->GetPolyData();
  const std::vector<FlatStrip> strips = readFlatStrips(flat);
  ASSERT_EQ(strips.size(), 3u);
  // By hand: thirds of h, each widened by 15 mm (15 / (mm per unit) in h's units) into its
  // neighbours, the mm scale being sqrt(A / (2 pi h)).
  const double h = d.logic->GetCylinderLength();
  const double mm = std::sqrt(surfaceArea(colon().mesh) / (kTwoPi * h));
  const double margin = 15.0 / mm;
  const double from[3] = {0.0, h / 3 - margin, 2 * h / 3 - margin};
  const double to[3] = {h / 3 + margin, 2 * h / 3 + margin, h};
  vtkDataArray* strip = flat->GetCellData()->GetArray(arrays::Strip);
  ASSERT_NE(strip, nullptr);
  const TriangleMesh plane = toTriangleMesh(flat);
  std::vector<double> area(3, 0.0);
  for (int f = 0; f < plane.faceCount(); ++f)
  {
    const Eigen::Vector3d a = plane.V.row(plane.F(f, 0)), b = plane.V.row(plane.F(f, 1)),
                          c = plane.V.row(plane.F(f, 2));
    area[static_cast<int>(strip->GetTuple1(f)) - 1] += 0.5 * (b - a).cross(c - a).z();
  }
  for (int k = 0; k < 3; ++k)
  {
    EXPECT_NEAR(strips[k].from, from[k], 1e-9 * h) << k;
    EXPECT_NEAR(strips[k].to, to[k], 1e-9 * h) << k;
    EXPECT_EQ(strips[k].segment, 1);
    EXPECT_DOUBLE_EQ(strips[k].offset.y(), 0.0); // all start at the bottom
    // Cut, not cropped: the strip's plane area is its rectangle's, to the rounding.
    EXPECT_NEAR(area[k], kTwoPi * (to[k] - from[k]), 1e-9 * area[k]) << k;
  }
  // A spot in an overlap is the same spot of the wall in both strips.
  for (int k = 0; k < 2; ++k)
  {
    const Eigen::Vector2d spot(1.3, (k + 1) * h / 3 + 0.4 * margin);
    double first[3], second[3], centre[3];
    const Eigen::Vector2d a = strips[k].place(spot), b = strips[k + 1].place(spot);
    ASSERT_TRUE(d.logic->QueryParameter(d.flat, d.centreline, a.x(), a.y()));
    EXPECT_EQ(d.logic->GetStrip(), k);
    d.logic->GetSurfacePoint(first);
    d.logic->GetCentrelinePoint(centre);
    ASSERT_TRUE(d.logic->QueryParameter(d.flat, d.centreline, b.x(), b.y()));
    EXPECT_EQ(d.logic->GetStrip(), k + 1);
    d.logic->GetSurfacePoint(second);
    EXPECT_LT(
        Eigen::Vector3d(first[0] - second[0], first[1] - second[1], first[2] - second[2]).norm(),
        1e-6);
    double again[3];
    d.logic->GetCentrelinePoint(again);
    EXPECT_LT(
        Eigen::Vector3d(centre[0] - again[0], centre[1] - again[1], centre[2] - again[2]).norm(),
        1e-9);
  }
  // Between the strips: no wall.
  EXPECT_FALSE(
      d.logic->QueryParameter(d.flat, d.centreline, 0.5 * (kTwoPi + strips[1].offset.x()), 1.0));

  // Automatic: more than one strip for this long colon, and no more than fill the view best.
  d.parameters->SetParameter(vtkVirtualDissectionLogic::StripsParameter, "0");
  ASSERT_TRUE(d.logic->Unfold(d.input, d.parameters, d.flat, d.centreline, d.centrelineModel));
  const size_t automatic = readFlatStrips(d.flat->GetPolyData()).size();
  const auto pixels = [&](double n)
  {
    return std::min(16.0 / (n * kTwoPi + (n - 1) * 0.05 * kTwoPi),
                    10.0 / std::min(h, h / n + 2.0 * margin));
  };
  EXPECT_GT(automatic, 1u);
  EXPECT_GE(pixels(automatic), pixels(automatic - 1));
  EXPECT_GE(pixels(automatic), pixels(automatic + 1));

  for (const char* bad : {"2.5", "-1", "13", "many"})
  {
    d.parameters->SetParameter(vtkVirtualDissectionLogic::StripsParameter, bad);
    EXPECT_FALSE(d.logic->Unfold(d.input, d.parameters, d.flat, d.centreline));
    EXPECT_NE(std::string(d.logic->GetErrorMessage()).find("Strips"), std::string::npos) << bad;
  }
  d.parameters->SetParameter(vtkVirtualDissectionLogic::StripsParameter, "2");
  d.parameters->SetParameter(vtkVirtualDissectionLogic::StripOverlapParameter, "-4");
  EXPECT_FALSE(d.logic->Unfold(d.input, d.parameters, d.flat, d.centreline));
  EXPECT_NE(std::string(d.logic->GetErrorMessage()).find("StripOverlap"), std::string::npos);
}

TEST(VirtualDissectionLogic, WarnsWhereTheMapIsNotToScale)
{
  // A cylinder maps to scale; a cone from radius 30 to 5 mm cannot: on a cylinder of one
  // circumference its narrow end's areas grow about (17.5 / 5)^2 = 12 times (area distortion
  // (12 + 1 / 12) / 2 = 6), while the mean stays moderate.
  Dissection plain(toPolyData(phantoms::openCylinder(10.0, 60.0, 48, 60)));
  ASSERT_TRUE(plain.logic->Unfold(plain.input, plain.parameters, plain.flat, plain.centreline))
      << plain.logic->GetErrorMessage();
  EXPECT_EQ(plain.logic->GetHighDistortionFraction(), 0.0);
  EXPECT_STREQ(plain.logic->GetDistortionWarning(), "");

  Dissection cone(toPolyData(phantoms::coneFrustum(30.0, 5.0, 100.0, 64, 80)));
  cone.parameters->SetParameter(vtkVirtualDissectionLogic::MethodParameter, "conformal");
  ASSERT_TRUE(cone.logic->Unfold(cone.input, cone.parameters, cone.flat, cone.centreline))
      << cone.logic->GetErrorMessage();
  EXPECT_GT(cone.logic->GetHighDistortionFraction(), 0.01);
  const std::string warning = cone.logic->GetDistortionWarning();
  EXPECT_NE(warning.find("not to scale"), std::string::npos) << warning;
  // At the narrow end, the second (the first end is the lower one, z = 0, the wide one).
  EXPECT_NE(warning.find(" and 100 % of the length"), std::string::npos) << warning;
  EXPECT_NE(std::string(cone.logic->GetReport()).find("Warning: the map changes areas"),
            std::string::npos);
  std::printf("cone: %s\n", warning.c_str());
}

TEST(VirtualDissectionLogic, FlatModelCarriesSurfacePositionsAndTheInputsCellArrays)
{
  Dissection d(colonModel());
  ASSERT_TRUE(d.logic->Unfold(d.input, d.parameters, d.flat, d.centreline))
      << d.logic->GetErrorMessage();
  vtkPolyData* flat = d.flat->GetPolyData();
  vtkDataArray* positions = flat->GetPointData()->GetArray(arrays::SurfacePosition);
  vtkDataArray* coordinates = flat->GetPointData()->GetArray(arrays::CylindricalCoordinates);
  vtkDataArray* labels = flat->GetCellData()->GetArray("PolypLabel");
  ASSERT_NE(positions, nullptr);
  ASSERT_NE(coordinates, nullptr);
  ASSERT_NE(flat->GetPointData()->GetNormals(), nullptr);
  ASSERT_NE(labels, nullptr);
  ASSERT_EQ(labels->GetNumberOfTuples(), flat->GetNumberOfPolys());
  ASSERT_NE(flat->GetCellData()->GetArray(arrays::DistortionArea), nullptr);
  const TriangleMesh& input = colon().mesh;
  const TriangleTree tree(input.V, input.F);
  // Every flat vertex sits at its (angle, axial) in the plane, and its surface position on the
  // input surface.
  double worstPlane = 0.0, worstSurface = 0.0;
  for (vtkIdType v = 0; v < flat->GetNumberOfPoints(); ++v)
  {
    double x[3];
    flat->GetPoint(v, x);
    worstPlane = std::max({worstPlane,
                           std::abs(std::remainder(x[0] - coordinates->GetComponent(v, 0), kTwoPi)),
                           std::abs(x[1] - coordinates->GetComponent(v, 1))});
    const Eigen::Vector3d p(positions->GetComponent(v, 0), positions->GetComponent(v, 1),
                            positions->GetComponent(v, 2));
    worstSurface = std::max(worstSurface, tree.closestPoint(p).distance);
  }
  EXPECT_LT(worstPlane, 1e-9);
  EXPECT_LT(worstSurface, 1e-9);
  // Each flat face carries the label of the input face it was cut from: the one under the
  // centre of its surface triangle.
  int mismatches = 0, polypFaces = 0;
  vtkNew<vtkIdList> corners;
  for (vtkIdType c = 0; c < flat->GetNumberOfPolys(); ++c)
  {
    flat->GetPolys()->GetCellAtId(c, corners);
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (vtkIdType k = 0; k < corners->GetNumberOfIds(); ++k)
    {
      const vtkIdType v = corners->GetId(k);
      centre += Eigen::Vector3d(positions->GetComponent(v, 0), positions->GetComponent(v, 1),
                                positions->GetComponent(v, 2));
    }
    centre /= static_cast<double>(corners->GetNumberOfIds());
    const int face = tree.closestPoint(centre).face;
    const int label = static_cast<int>(labels->GetComponent(c, 0));
    mismatches += label != colon().polypLabel[static_cast<size_t>(face)];
    polypFaces += label > 0;
  }
  EXPECT_EQ(mismatches, 0);
  EXPECT_GT(polypFaces, 0);
  EXPECT_EQ(std::string(d.centreline->GetMarkupType()), "Curve");
  EXPECT_GT(d.centreline->GetNumberOfControlPoints(), 100);
  EXPECT_GT(d.logic->GetCylinderLength(), 0.0);
}

TEST(VirtualDissectionLogic, ShadedViewShowsTheFlanksOfSessilePolypsDarker)
{
  if (!std::getenv("DISPLAY"))
  {
    GTEST_SKIP() << "no X display (run under xvfb-run)";
  }
  Dissection d(colonModel());
  ASSERT_TRUE(d.logic->Unfold(d.input, d.parameters, d.flat, d.centreline))
      << d.logic->GetErrorMessage();
  const std::string png = scratch("flat.png");
  const int width = 240;
  ASSERT_TRUE(d.logic->RenderFlatView(d.flat, width, 0, "", png.c_str()))
      << d.logic->GetErrorMessage();
  vtkNew<vtkPNGReader> reader;
  reader->SetFileName(png.c_str());
  reader->Update();
  vtkImageData* image = reader->GetOutput();
  const FlatImageLayout layout = layoutFlatImage(d.logic->GetCylinderLength(), width, 0);

  vtkPolyData* flat = d.flat->GetPolyData();
  vtkDataArray* labels = flat->GetCellData()->GetArray("PolypLabel");
  vtkDataArray* uv = flat->GetPointData()->GetArray(arrays::CylindricalCoordinates);
  vtkDataArray* normals = flat->GetPointData()->GetNormals();
  // Not blank: the wall is lit.
  double total = 0.0;
  int pixels = 0;
  for (int y = 0; y < layout.height; y += 7)
  {
    for (int x = 0; x < layout.width; x += 7)
    {
      total += brightness(image, {x, y});
      ++pixels;
    }
  }
  EXPECT_GT(total / pixels, 150.0);

  int checked = 0;
  for (size_t k = 0; k < colon().polyps.size(); ++k)
  {
    if (colon().polyps[k].kind != phantoms::Polyp::Kind::Sessile)
    {
      continue;
    }
    const int label = static_cast<int>(k) + 1;
    // The polyp's vertices in the flat view and their centroid and extent there.
    std::vector<vtkIdType> vertices;
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    for (vtkIdType f = 0; f < flat->GetNumberOfPolys(); ++f)
    {
      if (static_cast<int>(labels->GetComponent(f, 0)) != label)
      {
        continue;
      }
      vtkIdType size;
      const vtkIdType* ids;
      flat->GetCellPoints(f, size, ids);
      for (vtkIdType i = 0; i < size; ++i)
      {
        vertices.push_back(ids[i]);
        centre += Eigen::Vector2d(uv->GetComponent(ids[i], 0), uv->GetComponent(ids[i], 1));
      }
    }
    ASSERT_FALSE(vertices.empty());
    centre /= static_cast<double>(vertices.size());
    double extent = 0.0;
    for (vtkIdType v : vertices)
    {
      extent = std::max(
          extent,
          (Eigen::Vector2d(uv->GetComponent(v, 0), uv->GetComponent(v, 1)) - centre).norm());
    }
    // Flanks: the polyp's vertices whose normals turn furthest from the viewer.
    std::sort(vertices.begin(), vertices.end(),
              [&](vtkIdType a, vtkIdType b)
              { return normals->GetComponent(a, 2) < normals->GetComponent(b, 2); });
    double flank = 0.0;
    const size_t flankCount = std::max<size_t>(3, vertices.size() / 10);
    for (size_t i = 0; i < flankCount; ++i)
    {
      flank += brightness(image, layout.pixelOfParameter(uv->GetComponent(vertices[i], 0),
                                                         uv->GetComponent(vertices[i], 1)));
    }
    flank /= static_cast<double>(flankCount);
    // A ring of wall around the polyp.
    std::vector<double> ring;
    for (vtkIdType v = 0; v < flat->GetNumberOfPoints(); ++v)
    {
      const Eigen::Vector2d p(uv->GetComponent(v, 0), uv->GetComponent(v, 1));
      const double distance = (p - centre).norm();
      if (distance > 1.5 * extent && distance < 2.5 * extent)
      {
        ring.push_back(brightness(image, layout.pixelOfParameter(p.x(), p.y())));
      }
    }
    ASSERT_GT(ring.size(), 10u);
    std::nth_element(ring.begin(), ring.begin() + ring.size() / 2, ring.end());
    EXPECT_LT(flank, ring[ring.size() / 2]) << "sessile polyp " << label;
    ++checked;
  }
  EXPECT_GT(checked, 0);
  std::remove(png.c_str());
}

TEST(Markups, CentrelineFileFollowsSlicersSchemaAndReadsBack)
{
  vtkNew<vtkTubularMarkupsNode> node;
  node->SetName("Centreline");
  node->SetMarkupType("Curve");
  node->AddControlPoint(1.0, 2.0, 3.0);
  node->AddControlPoint(-4.0, 5.5, 6.0);
  const std::string path = scratch("curve.mrk.json");
  writeMarkups(node, path);
  nlohmann::json document;
  std::ifstream(path) >> document;
  ASSERT_TRUE(document["@schema"].is_string());
  EXPECT_TRUE(std::regex_match(document["@schema"].get<std::string>(),
                               std::regex(".*markups-schema-v1\\.[0-9]+\\.[0-9]+\\.json#*$")));
  ASSERT_TRUE(document["markups"].is_array());
  const auto& markup = document["markups"][0];
  EXPECT_EQ(markup["type"], "Curve");
  EXPECT_EQ(markup["coordinateSystem"], "LPS");
  ASSERT_EQ(markup["controlPoints"].size(), 2u);
  // RAS (1, 2, 3) is LPS (-1, -2, 3).
  EXPECT_DOUBLE_EQ(markup["controlPoints"][0]["position"][0].get<double>(), -1.0);
  EXPECT_DOUBLE_EQ(markup["controlPoints"][0]["position"][1].get<double>(), -2.0);
  EXPECT_EQ(markup["controlPoints"][0]["positionStatus"], "defined");
  vtkSmartPointer<vtkTubularMarkupsNode> back = readMarkups(path);
  EXPECT_EQ(std::string(back->GetMarkupType()), "Curve");
  ASSERT_EQ(back->GetNumberOfControlPoints(), 2);
  double p[3];
  back->GetNthControlPointPosition(1, p);
  EXPECT_DOUBLE_EQ(p[0], -4.0);
  EXPECT_DOUBLE_EQ(p[1], 5.5);
  EXPECT_DOUBLE_EQ(p[2], 6.0);
  std::remove(path.c_str());
}

TEST(VirtualDissectionCli, QueriesAPixelAndFindsItAgainFromItsPoint)
{
  const std::string input = scratch("colon.vtp"), flat = scratch("flat.vtp");
  const std::string centreline = scratch("centreline.mrk.json"), returns = scratch("returns.txt");
  writeSurface(colonModel(), input);
  const auto first = test::runProcess(
      VIRTUALDISSECTION_EXECUTABLE, {input, flat, "--centerline", centreline, "--imageWidth", "200",
                                     "--query-pixel", "100,700", "--returnparameterfile", returns});
  ASSERT_EQ(first.exitCode, 0) << first.err;
  EXPECT_NE(first.out.find("<filter-end>"), std::string::npos);
  const std::string values = test::slurp(returns);
  std::smatch match;
  ASSERT_TRUE(std::regex_search(
      values, match, std::regex("surfacePointRAS = ([-0-9.e+]+),([-0-9.e+]+),([-0-9.e+]+)")))
      << values;
  for (const char* name : {"centerlinePointRAS", "cameraPositionRAS", "cameraFocalPointRAS",
                           "cameraViewUpRAS", "cameraFallback", "cylinderLength"})
  {
    EXPECT_NE(values.find(std::string(name) + " = "), std::string::npos) << name;
  }
  // Back from the 3D point (given in LPS, as Slicer passes points) to its pixel.
  const std::string lps = std::to_string(-std::stod(match[1])) + "," +
                          std::to_string(-std::stod(match[2])) + "," + std::string(match[3]);
  const std::string parameterized = scratch("flat-again.vtp");
  const auto second = test::runProcess(VIRTUALDISSECTION_EXECUTABLE,
                                       {input, parameterized, "--imageWidth", "200",
                                        "--query-point", lps, "--returnparameterfile", returns});
  ASSERT_EQ(second.exitCode, 0) << second.err;
  std::smatch pixel;
  const std::string again = test::slurp(returns);
  ASSERT_TRUE(std::regex_search(again, pixel, std::regex("pointPixel = ([0-9]+),([0-9]+)")))
      << again;
  EXPECT_LE(std::abs(std::stoi(pixel[1]) - 100), 1);
  EXPECT_LE(std::abs(std::stoi(pixel[2]) - 700), 1);
  vtkSmartPointer<vtkTubularMarkupsNode> line = readMarkups(centreline);
  EXPECT_EQ(std::string(line->GetMarkupType()), "Curve");
  for (const auto& path : {input, flat, centreline, returns, parameterized})
  {
    std::remove(path.c_str());
  }
}

TEST(VirtualDissectionCli, RefusesAModelWithThreeBoundariesWithoutWritingAnything)
{
  const std::string input = scratch("three.vtp"), flat = scratch("three-flat.vtp");
  writeSurface(toPolyData(phantoms::cylinderWithSideHole()), input);
  const auto result = test::runProcess(VIRTUALDISSECTION_EXECUTABLE, {input, flat});
  EXPECT_EQ(result.exitCode, 1);
  EXPECT_NE(result.err.find("3 boundary loops"), std::string::npos) << result.err;
  EXPECT_FALSE(test::fileExists(flat));
  std::remove(input.c_str());
}

TEST(VirtualDissectionLogic, TheLocalScaleIsThatOfTheMapAtTheSpot)
{
  // A cylinder maps to one scale: sqrt(A / (2 pi h)) mm per unit everywhere (its radius).
  Dissection tube(toPolyData(phantoms::openCylinder(10.0, 60.0, 48, 60)));
  ASSERT_TRUE(tube.logic->Unfold(tube.input, tube.parameters, tube.flat, tube.centreline));
  const double h = tube.logic->GetCylinderLength();
  for (const double axial : {0.23 * h, 0.5 * h, 0.81 * h})
  {
    ASSERT_TRUE(tube.logic->QueryParameter(tube.flat, tube.centreline, 2.0, axial));
    EXPECT_NEAR(tube.logic->GetLocalScale(), 10.0, 0.15) << axial;
  }
  // The conformal map of a surface of revolution scales it by its local radius (angle s, axial
  // t = integral of ds / r): on a cone from radius 15 to 7 mm the flat view's scale at a spot is
  // that spot's distance from the axis.
  Dissection cone(toPolyData(phantoms::coneFrustum(15.0, 7.0, 60.0, 96, 120)));
  cone.parameters->SetParameter(vtkVirtualDissectionLogic::MethodParameter, "conformal");
  ASSERT_TRUE(cone.logic->Unfold(cone.input, cone.parameters, cone.flat, cone.centreline))
      << cone.logic->GetErrorMessage();
  const double length = cone.logic->GetCylinderLength();
  double smallest = 1e9, largest = 0.0;
  for (const double axial : {0.1, 0.3, 0.5, 0.7, 0.9})
  {
    ASSERT_TRUE(cone.logic->QueryParameter(cone.flat, cone.centreline, 1.7, axial * length));
    double p[3];
    cone.logic->GetSurfacePoint(p);
    const double radius = std::hypot(p[0], p[1]);
    EXPECT_NEAR(cone.logic->GetLocalScale(), radius, 0.03 * radius) << axial;
    smallest = std::min(smallest, radius);
    largest = std::max(largest, radius);
  }
  EXPECT_GT(largest / smallest, 1.6); // the scale does change along the view
}
