#include "Mesh/MeshTopology.h"
#include "Phantoms/TubePhantoms.h"

#include <gtest/gtest.h>

#include <set>

using namespace tubular;

TEST(Phantoms, AreDeterministic)
{
  const phantoms::ColonPhantom a = phantoms::colonPhantom();
  const phantoms::ColonPhantom b = phantoms::colonPhantom();
  EXPECT_EQ(a.mesh.V, b.mesh.V);
  EXPECT_EQ(a.mesh.F, b.mesh.F);
  EXPECT_EQ(a.polypLabel, b.polypLabel);
  phantoms::ColonSpec other;
  other.seed = 8;
  EXPECT_NE(phantoms::colonPhantom(other).mesh.V, a.mesh.V);
}

TEST(Phantoms, ColonIsATubeWithLabelledPolypsOfBothKinds)
{
  const phantoms::ColonPhantom colon = phantoms::colonPhantom();
  EXPECT_TRUE(tubeProblems(analyzeTopology(colon.mesh)).empty());
  std::set<int> labels(colon.polypLabel.begin(), colon.polypLabel.end());
  EXPECT_EQ(labels.size(), colon.polyps.size() + 1);
  int sessile = 0, pedunculated = 0;
  for (const auto& polyp : colon.polyps)
  {
    (polyp.kind == phantoms::Polyp::Kind::Sessile ? sessile : pedunculated)++;
  }
  EXPECT_GT(sessile, 0);
  EXPECT_GT(pedunculated, 0);
}

TEST(Phantoms, ColonResolutionScalesPast650000Vertices)
{
  phantoms::ColonSpec spec;
  spec.vertexCount = 650000;
  const phantoms::ColonPhantom colon = phantoms::colonPhantom(spec);
  EXPECT_GE(colon.mesh.vertexCount(), 650000);
  EXPECT_GE(colon.mesh.faceCount(), 1290000);
}

TEST(Phantoms, BoneIsClosedGenusZero)
{
  const TopologyReport report = analyzeTopology(phantoms::boneLikeSurface());
  EXPECT_TRUE(report.isClosed());
  EXPECT_EQ(report.genus, 0);
  EXPECT_TRUE(report.isCleanManifold());
}
