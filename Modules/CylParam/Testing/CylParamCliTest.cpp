#include "IO/MeshConversion.h"
#include "IO/MeshIO.h"
#include "Mesh/MeshConnectivity.h"
#include "Mesh/MeshGeometry.h"
#include "Mesh/MeshTopology.h"
#include "Phantoms/DefectPhantoms.h"
#include "Phantoms/TubePhantoms.h"
#include "RunProcess.h"
#include "Scene/ArrayNames.h"

#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <regex>

using namespace tubular;
using tubular::test::fileExists;
using tubular::test::runProcess;
using tubular::test::slurp;

namespace
{

std::string scratch(const std::string& name)
{
  return ::testing::TempDir() + "cylparam-cli-" + std::to_string(::getpid()) + "-" + name;
}

struct BadInput
{
  std::string file;
  std::string expected; // a phrase the message must contain
};

std::vector<BadInput> writeBadInputs()
{
  std::vector<BadInput> inputs;
  const auto add = [&](const std::string& name, const TriangleMesh& mesh, const std::string& phrase)
  {
    const std::string path = scratch(name);
    writeSurface(toPolyData(mesh), path);
    inputs.push_back({path, phrase});
  };
  add("closed.vtp", phantoms::boneLikeSurface(100.0, 3000), "closed surface");
  add("three-ends.vtk", phantoms::cylinderWithSideHole(), "3 boundary loops (16, 16, 6 edges)");
  add("two.stl", phantoms::twoCylinders(), "2 separate components");

  const std::string empty = scratch("empty.stl");
  std::ofstream(empty).close();
  inputs.push_back({empty, "empty"});

  const std::string nan = scratch("nan.obj");
  std::ofstream(nan) << "v 0 0 0\nv 1 0 0\nv nan 1 0\nv 0 0 1\nf 1 2 3\nf 1 3 4\nf 1 4 2\n";
  inputs.push_back({nan, "NaN"});
  TriangleMesh withNan = phantoms::openCylinder(1.0, 3.0, 12, 6);
  withNan.V(5, 2) = std::nan("");
  add("nan.vtp", withNan, "NaN");

  const std::string truncated = scratch("truncated.stl");
  writeSurface(toPolyData(phantoms::openCylinder(1.0, 3.0, 12, 6)), truncated);
  const std::string bytes = slurp(truncated);
  std::ofstream(truncated, std::ios::binary) << bytes.substr(0, bytes.size() - 100);
  inputs.push_back({truncated, "truncated"});

  const std::string unknown = scratch("surface.xyz");
  std::ofstream(unknown) << "1 2 3\n";
  inputs.push_back({unknown, "unknown surface file extension"});
  return inputs;
}

} // namespace

TEST(CylParamCli, RefusesAHandleOnlyWhenTheRepairIsOff)
{
  // A colon whose fold touches the opposite wall (a handle): refused with --noRepair (where the
  // handle is, and the remedy that matches the command line), repaired without it.
  const std::string input = scratch("handle.ply");
  phantoms::ColonSpec spec;
  spec.vertexCount = 8000;
  writeSurface(toPolyData(phantoms::colonWithTouchingFolds(spec, false, 0.3)), input);
  const std::string before = slurp(input);
  const std::string output = scratch("handle-out.vtp");
  const auto refused = runProcess(CYLPARAM_EXECUTABLE, {input, output, "--noRepair"});
  EXPECT_NE(refused.exitCode, 0);
  EXPECT_NE(refused.err.find(input), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("genus 1"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("handles near ("), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("the repair is off (noRepair)"), std::string::npos) << refused.err;
  EXPECT_FALSE(fileExists(output));
  const std::string parameters = scratch("handle-rp.txt");
  const auto repaired =
      runProcess(CYLPARAM_EXECUTABLE, {input, output, "--returnparameterfile", parameters});
  EXPECT_EQ(repaired.exitCode, 0) << repaired.err;
  EXPECT_NE(repaired.err.find("warning: input repaired genus 1"), std::string::npos)
      << repaired.err;
  EXPECT_NE(slurp(parameters).find("repaired = true"), std::string::npos) << slurp(parameters);
  EXPECT_TRUE(fileExists(output));
  EXPECT_EQ(slurp(input), before);
  std::remove(output.c_str());
  std::remove(parameters.c_str());
  std::remove(input.c_str());

  // Sheets that touch (a triangle hinged on an edge): the same, mended by voxelizing.
  const std::string fin = scratch("fin.obj");
  writeSurface(toPolyData(phantoms::cylinderWithFin()), fin);
  const auto finRefused = runProcess(CYLPARAM_EXECUTABLE, {fin, output, "--noRepair"});
  EXPECT_NE(finRefused.exitCode, 0);
  EXPECT_NE(finRefused.err.find("non-manifold edge"), std::string::npos) << finRefused.err;
  EXPECT_FALSE(fileExists(output));
  const auto finRepaired = runProcess(CYLPARAM_EXECUTABLE, {fin, output});
  EXPECT_EQ(finRepaired.exitCode, 0) << finRepaired.err;
  EXPECT_NE(finRepaired.err.find("voxelized at"), std::string::npos) << finRepaired.err;
  std::remove(output.c_str());
  std::remove(fin.c_str());
}

TEST(CylParamCli, AClosedColonWithAHandleIsRepairedThenOpenedAtTheGivenPoints)
{
  // The whole closed colon with a fold touching the opposite wall, given with --openEnds and
  // its two ends: repaired first, then opened there, parameterized without a flipped triangle.
  phantoms::ColonSpec spec;
  spec.vertexCount = 12000;
  const TriangleMesh open = phantoms::colonPhantom(spec).mesh;
  const auto loops = boundaryLoops(open, buildConnectivity(open));
  ASSERT_EQ(loops.size(), 2u);
  const std::string input = scratch("closed-colon-handle.vtp");
  writeSurface(toPolyData(phantoms::colonWithTouchingFolds(spec, true, 0.3)), input);
  const std::string output = scratch("closed-colon-out.vtp");
  const std::string parameters = scratch("closed-colon-rp.txt");
  std::vector<std::string> arguments = {input, output, "--openEnds", "--returnparameterfile",
                                        parameters};
  for (const auto& loop : loops)
  {
    const Eigen::Vector3d c = loopCentroid(open, loop); // RAS; the command line is LPS
    arguments.push_back("--openingPoint");
    arguments.push_back(std::to_string(-c.x()) + "," + std::to_string(-c.y()) + "," +
                        std::to_string(c.z()));
  }
  const auto result = runProcess(CYLPARAM_EXECUTABLE, arguments);
  ASSERT_EQ(result.exitCode, 0) << result.err;
  EXPECT_NE(result.err.find("warning: input repaired genus 1 (1 handle)"), std::string::npos)
      << result.err;
  const std::string returned = slurp(parameters);
  EXPECT_NE(returned.find("repaired = true"), std::string::npos) << returned;
  EXPECT_NE(returned.find("flippedTriangles = 0"), std::string::npos) << returned;
  EXPECT_NE(returned.find("repairDefect = genus 1 (1 handle) (handle near ("), std::string::npos)
      << returned;
  const TriangleMesh written = toTriangleMesh(readSurface(output));
  const TopologyReport topology = analyzeTopology(written);
  EXPECT_EQ(topology.genus, 0);
  EXPECT_EQ(topology.boundaryLoopSizes.size(), 2u);
  vtkSmartPointer<vtkPolyData> model = readSurface(output);
  EXPECT_NE(model->GetFieldData()->GetAbstractArray(arrays::SurfaceRepair), nullptr);
  std::remove(input.c_str());
  std::remove(output.c_str());
  std::remove(parameters.c_str());
}

TEST(CylParamCli, RefusesBadInputsWithoutOutputAndWithoutTouchingTheInput)
{
  for (const BadInput& input : writeBadInputs())
  {
    const std::string before = slurp(input.file);
    const std::string output = scratch("out.vtp");
    const auto result = runProcess(CYLPARAM_EXECUTABLE, {input.file, output});
    EXPECT_NE(result.exitCode, 0) << input.file;
    EXPECT_NE(result.err.find(input.file), std::string::npos) << result.err;
    EXPECT_NE(result.err.find(input.expected), std::string::npos) << result.err;
    EXPECT_FALSE(fileExists(output)) << input.file;
    EXPECT_EQ(slurp(input.file), before) << input.file;
    std::remove(input.file.c_str());
  }
}

TEST(CylParamCli, OpensAClosedSurfaceWhenAsked)
{
  const std::string input = scratch("bone.vtk");
  const std::string output = scratch("bone-out.vtp");
  writeSurface(toPolyData(phantoms::boneLikeSurface(100.0, 3000)), input);
  const auto result = runProcess(CYLPARAM_EXECUTABLE, {input, output, "--openEnds"});
  ASSERT_EQ(result.exitCode, 0) << result.err;
  // The output is the bone opened into a tube: one component, genus 0, two boundary loops,
  // a disc's worth of vertices fewer than the input, every one mapped onto the cylinder.
  const TriangleMesh closed = toTriangleMesh(readSurface(input));
  vtkSmartPointer<vtkPolyData> mapped = readSurface(output);
  const TriangleMesh opened = toTriangleMesh(mapped);
  const TopologyReport topology = analyzeTopology(opened);
  EXPECT_EQ(topology.componentCount, 1);
  EXPECT_EQ(topology.genus, 0);
  EXPECT_EQ(topology.boundaryLoopSizes.size(), 2u);
  EXPECT_LT(opened.vertexCount(), closed.vertexCount());
  EXPECT_GT(opened.vertexCount(), 0.9 * closed.vertexCount());
  vtkDataArray* uv = mapped->GetPointData()->GetArray(arrays::CylindricalCoordinates);
  ASSERT_NE(uv, nullptr);
  double axial[2];
  uv->GetRange(axial, 1);
  EXPECT_NEAR(axial[0], 0.0, 1e-9);
  EXPECT_GT(axial[1], 1.0); // an elongated bone maps onto a cylinder longer than it is wide
  std::remove(input.c_str());
  std::remove(output.c_str());
}

TEST(CylParamCli, SpeaksSlicersProgressProtocolAndReturnsTheLength)
{
  const std::string input = scratch("cylinder.stl");
  const std::string output = scratch("cylinder-out.vtk");
  const std::string returns = scratch("returns.txt");
  const double radius = 2.0, length = 10.0;
  const TriangleMesh cylinder = phantoms::openCylinder(radius, length, 40, 40);
  writeSurface(toPolyData(cylinder), input);
  const auto result = runProcess(CYLPARAM_EXECUTABLE, {input, output, "--method", "conformal",
                                                       "--returnparameterfile", returns});
  ASSERT_EQ(result.exitCode, 0) << result.err;
  const std::string& text = result.out;
  const auto start = text.find("<filter-start>");
  const auto end = text.find("<filter-end>");
  ASSERT_NE(start, std::string::npos);
  ASSERT_NE(end, std::string::npos);
  const std::regex progress("<filter-progress>([0-9.eE+-]+)</filter-progress>");
  double last = 0.0;
  int count = 0;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), progress);
       it != std::sregex_iterator(); ++it)
  {
    const double value = std::stod((*it)[1]);
    EXPECT_GE(value, 0.0);
    EXPECT_LE(value, 1.0);
    EXPECT_GE(value, last);
    EXPECT_GT(static_cast<size_t>(it->position()), start);
    EXPECT_LT(static_cast<size_t>(it->position()), end);
    last = value;
    ++count;
  }
  EXPECT_GE(count, 3);
  EXPECT_DOUBLE_EQ(last, 1.0);

  const std::string values = slurp(returns);
  const std::regex lengthLine("cylinderLength = ([0-9.eE+-]+)");
  std::smatch match;
  ASSERT_TRUE(std::regex_search(values, match, lengthLine)) << values;
  EXPECT_NEAR(std::stod(match[1]), length / radius, 0.01 * length / radius);
  for (const char* name : {"distortionDirichlet", "distortionStretch", "distortionArea",
                           "distortionAngle", "flippedTriangles", "flippedEars"})
  {
    EXPECT_NE(values.find(std::string(name) + " = "), std::string::npos) << name;
  }

  // The output is written in LPS with its tag and reads back onto the input's RAS positions,
  // vertex by vertex (a point flipped to (-x, -y) lands on another vertex of the cylinder, so
  // only the vertex's own input position tells). Input ids count the vertices as the input
  // file is read (an STL file numbers them by first appearance).
  const TriangleMesh read = toTriangleMesh(readSurface(input));
  SurfaceFileInfo info;
  vtkSmartPointer<vtkPolyData> written = readSurface(output, &info);
  EXPECT_TRUE(info.spaceTagFound);
  EXPECT_EQ(info.space, CoordinateSystem::LPS);
  ASSERT_EQ(written->GetNumberOfPoints(), cylinder.vertexCount());
  vtkDataArray* inputIds = written->GetPointData()->GetArray(arrays::InputVertexId);
  ASSERT_NE(inputIds, nullptr);
  double worst = 0.0;
  for (vtkIdType v = 0; v < written->GetNumberOfPoints(); ++v)
  {
    const auto id = static_cast<int>(inputIds->GetComponent(v, 0));
    ASSERT_GE(id, 0);
    ASSERT_LT(id, read.vertexCount());
    double x[3];
    written->GetPoint(v, x);
    worst =
        std::max(worst, (Eigen::Vector3d(x[0], x[1], x[2]) - read.V.row(id).transpose()).norm());
  }
  EXPECT_LT(worst, 1e-6);
  for (const auto& path : {input, output, returns})
  {
    std::remove(path.c_str());
  }
}

TEST(CylParamCli, NeverWritesOverItsInput)
{
  const std::string input = scratch("self.vtp");
  writeSurface(toPolyData(phantoms::openCylinder(1.0, 3.0, 12, 6)), input);
  const std::string before = slurp(input);
  const auto result = runProcess(CYLPARAM_EXECUTABLE, {input, input});
  EXPECT_NE(result.exitCode, 0);
  EXPECT_NE(result.err.find("is the input file"), std::string::npos) << result.err;
  EXPECT_EQ(slurp(input), before);
  std::remove(input.c_str());
}

TEST(CylParamCli, RefusesABadCommandLine)
{
  const auto unknown = runProcess(CYLPARAM_EXECUTABLE, {"a.vtp", "b.vtp", "--no-such-flag"});
  EXPECT_EQ(unknown.exitCode, 2);
  EXPECT_NE(unknown.err.find("unknown option '--no-such-flag'"), std::string::npos);
  const auto method = runProcess(CYLPARAM_EXECUTABLE, {"a.vtp", "b.vtp", "--method", "best"});
  EXPECT_EQ(method.exitCode, 2);
  EXPECT_NE(method.err.find("conformal, haker"), std::string::npos);
  const auto pins = runProcess(
      CYLPARAM_EXECUTABLE, {"a.vtp", "b.vtp", "--pinVertices", "1,2", "--pinPositions", "0.5,1"});
  EXPECT_EQ(pins.exitCode, 2);
  EXPECT_NE(pins.err.find("--pinPositions"), std::string::npos);
}
