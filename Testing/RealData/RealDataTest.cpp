// Tests on real surfaces from public repositories (../shared/data/real); each is skipped when
// its file is absent.
#include "Core/Errors.h"
#include "IO/MeshConversion.h"
#include "IO/MeshIO.h"
#include "Mesh/MeshTopology.h"
#include "Parameterization/TubeParameterization.h"

#include <vtkPolyData.h>

#include <gtest/gtest.h>

#include <fstream>

using namespace tubular;

namespace
{

std::string realData(const std::string& name)
{
  return std::string(TUBULAR_REAL_DATA_DIR) + "/" + name;
}

bool present(const std::string& path)
{
  return std::ifstream(path).good();
}

#define REQUIRE_REAL_DATA(path)                                                                    \
  if (!present(path))                                                                              \
  {                                                                                                \
    GTEST_SKIP() << "real data set absent: " << path;                                              \
  }

} // namespace

TEST(RealData, VeinIsMappedWithoutFlipsAfterFlippingItsTwoEars)
{
  const std::string path = realData("vessel-segment-vein.stl");
  REQUIRE_REAL_DATA(path);
  const TriangleMesh vein = toTriangleMesh(readSurface(path));
  EXPECT_EQ(vein.vertexCount(), 330);
  EXPECT_EQ(vein.faceCount(), 600);
  TubeParameterizationOptions conformal;
  conformal.method = ParameterizationMethod::Conformal;
  const TubeParameterization result = parameterizeTube(vein, conformal);
  EXPECT_EQ(result.tube.flippedEarCount, 2);
  EXPECT_TRUE(result.distortion.flippedFaces.empty());
  EXPECT_NEAR(result.distortion.totalAngle, 1.0003, 0.0005);
  TubeParameterizationOptions haker;
  haker.method = ParameterizationMethod::Haker;
  EXPECT_TRUE(parameterizeTube(vein, haker).distortion.flippedFaces.empty());
  TubeParameterizationOptions stretch;
  stretch.method = ParameterizationMethod::Stretch;
  const TubeParameterization balanced = parameterizeTube(vein, stretch);
  EXPECT_TRUE(balanced.distortion.flippedFaces.empty());
  EXPECT_LE(balanced.distortion.totalStretch, result.distortion.totalStretch);
}

TEST(RealData, ArteryWithThreeEndsIsRefusedNamingItsBoundaries)
{
  const std::string path = realData("vessel-three-ends-artery.stl");
  REQUIRE_REAL_DATA(path);
  const TriangleMesh artery = toTriangleMesh(readSurface(path));
  try
  {
    parameterizeTube(artery);
    FAIL() << "a surface with three ends was accepted";
  }
  catch (const TopologyError& error)
  {
    EXPECT_NE(std::string(error.what()).find("3 boundary loops"), std::string::npos)
        << error.what();
  }
}

TEST(RealData, AortaBifurcationIsRefusedWithItsLoopSizes)
{
  const std::string path = realData("aorta-bifurcation-open-ends.stl");
  REQUIRE_REAL_DATA(path);
  const TriangleMesh aorta = toTriangleMesh(readSurface(path));
  EXPECT_EQ(aorta.vertexCount(), 6068);
  EXPECT_EQ(tubeProblems(analyzeTopology(aorta)).at(0),
            "3 boundary loops (113, 72, 66 edges); a tube has exactly 2");
}

TEST(RealData, FemurOpenedAtItsEndsIsAGenusZeroTubeMappedWithoutFlips)
{
  for (const char* name : {"femur-VSD001.vtk", "femur-VSD002.vtk"})
  {
    const std::string path = realData(name);
    REQUIRE_REAL_DATA(path);
    const TriangleMesh femur = toTriangleMesh(readSurface(path));
    const TopologyReport closed = analyzeTopology(femur);
    EXPECT_TRUE(closed.isClosed());
    EXPECT_EQ(closed.genus, 0);
    TubeParameterizationOptions options;
    options.method = ParameterizationMethod::Conformal;
    options.preparation.openClosedSurface = true;
    const TubeParameterization result = parameterizeTube(femur, options);
    EXPECT_EQ(result.tube.topology.boundaryLoopSizes.size(), 2u) << name;
    EXPECT_EQ(result.tube.topology.genus, 0) << name;
    EXPECT_TRUE(result.distortion.flippedFaces.empty()) << name;
    EXPECT_TRUE(result.distortion.degenerateFaces.empty()) << name;
    options.method = ParameterizationMethod::Stretch;
    const TubeParameterization stretch = parameterizeTube(femur, options);
    EXPECT_TRUE(stretch.distortion.flippedFaces.empty()) << name;
    EXPECT_LT(stretch.distortion.totalStretch, result.distortion.totalStretch) << name;
  }
}
