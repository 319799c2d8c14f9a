// TubularSSM with its default settings on 32 bent tubes of two groups (the swelling higher in
// one), in random poses: every level runs and is kept, none stops on its start, and the model is
// written. Labelled slow (about a minute on two cores, every default): the default test run
// leaves it out; `ctest -L slow` runs it.

#include "FeatureTransfer.h"
#include "IO/PhantomFiles.h"
#include "RunProcess.h"
#include "TubularSSMTestSupport.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

using namespace tubular;
using namespace tubular::test;

TEST(TubularSSMSlow, ThirtyTwoBentTubesOfTwoGroupsRunEveryLevelWithTheDefaults)
{
  const std::string in = freshFolder("slow-in"), out = freshFolder("slow-out") + "/model";
  phantoms::FeatureTubeSpec spec;
  spec.count = 32;
  spec.swellingHeights = {2.5, 4.5};
  const std::vector<phantoms::FeatureTube> tubes = writeFeatureTubePopulation(in, spec);
  const ProcessResult r =
      runProcess(TUBULAR_EXECUTABLE, {"ssm", "build", in, out, "--threads", "2"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(r.err.find("could not proceed"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("starts at det J"), std::string::npos) << r.err;
  const nlohmann::json summary = nlohmann::json::parse(slurp(out + "/summary.json"));
  EXPECT_EQ(summary["subjectsModelled"].get<int>(), 32);
  ASSERT_EQ(summary["stages"].size(), 4u);
  for (const auto& stage : summary["stages"])
  {
    EXPECT_TRUE(stage["kept"].get<bool>()) << stage.dump();
    EXPECT_FALSE(stage["failed"].get<bool>()) << stage.dump();
  }
  const FeatureErrors rigid = featureErrors(out, "rigid", tubes);
  const FeatureErrors last = featureErrors(out, "", tubes);
  std::cout << "bump " << rigid.bump << " -> " << last.bump << " mm, swelling " << rigid.swelling
            << " -> " << last.swelling << " mm\n";
  // The levels bring the sliding swellings closer and keep the bumps where the rigid stage had
  // them (within the measure's resolution, about one landmark spacing, 1.3 mm here).
  EXPECT_LT(last.swelling, 0.8 * rigid.swelling);
  EXPECT_LE(last.bump, rigid.bump + 1.3);
}
