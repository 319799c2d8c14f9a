// TubularSSM on a population with a known correspondence, judged from the files the command
// writes: 16 open tubes in random poses, half of them with the preparation's first end at the
// other end, each with a bump near one end at a fixed angle and a swelling further along, both
// placed independently of the tube's length. Every subject ends the same way round, the end
// orders are reported, no stage makes a feature's correspondence worse, and the final transfer
// error of each feature is at most 3 mm.

#include "FeatureTransfer.h"
#include "IO/PhantomFiles.h"
#include "RunProcess.h"
#include "TubularSSMTestSupport.h"

#include <vtkDataArray.h>
#include <vtkPointData.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <map>
#include <set>

using namespace tubular;
using namespace tubular::test;

namespace
{

Eigen::Vector3d lpsToRas(const Eigen::Vector3d& p)
{
  return Eigen::Vector3d(-p.x(), -p.y(), p.z());
}

} // namespace

TEST(TubularSSMCorrespondence, KnownFeaturesMeetWhateverThePosesAndEndOrders)
{
  const std::string in = freshFolder("known-in"), out = freshFolder("known-out") + "/model";
  phantoms::FeatureTubeSpec spec; // 16 tubes
  const std::vector<phantoms::FeatureTube> tubes = writeFeatureTubePopulation(in, spec);
  const ProcessResult r =
      runProcess(TUBULAR_EXECUTABLE, {"ssm", "build", in, out, "--threads", "2"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const nlohmann::json summary = nlohmann::json::parse(slurp(out + "/summary.json"));
  std::vector<std::string> ids;
  std::vector<Eigen::Vector3d> bumps, swellings;
  for (int i = 0; i < spec.count; ++i)
  {
    ids.push_back(featureTubeId(i, spec.count));
    bumps.push_back(tubes[i].bumpTop);
    swellings.push_back(tubes[i].swellingCrest);
  }
  // features.csv holds the same features (LPS).
  {
    std::ifstream table(in + "/features.csv");
    std::string line;
    std::getline(table, line);
    std::getline(table, line);
    double x, y, z;
    ASSERT_EQ(std::sscanf(line.c_str(), "tube-01,%lf %lf %lf", &x, &y, &z), 3) << line;
    EXPECT_LT((lpsToRas(Eigen::Vector3d(x, y, z)) - bumps[0]).norm(), 1e-6);
  }
  const auto stageFiles = [&](const std::string& stage)
  {
    std::vector<Corresponded> subjects;
    for (const std::string& id : ids)
    {
      subjects.push_back(readCorresponded(out + "/stages/" + stage + "/" + id + ".vtp"));
    }
    return subjects;
  };
  // The resolution of the measure: a landmark grid spacing (nearest neighbour on the mean).
  const Corresponded first = readCorresponded(out + "/corresponded/" + ids[0] + ".vtp");
  double spacing = 0.0;
  for (Eigen::Index k = 0; k < first.points.rows(); k += 97)
  {
    double nearest = 1e300;
    for (Eigen::Index m = 0; m < first.points.rows(); ++m)
    {
      if (m != k)
      {
        nearest = std::min(nearest, (first.points.row(m) - first.points.row(k)).norm());
      }
    }
    spacing = std::max(spacing, nearest);
  }
  ASSERT_GT(spacing, 0.3);
  ASSERT_LT(spacing, 2.0);
  std::vector<std::string> stages{"rigid"};
  for (const auto& stage : summary["stages"])
  {
    if (stage["kept"].get<bool>() && stage["name"] != "rigid")
    {
      stages.push_back(stage["name"]);
    }
  }
  ASSERT_EQ(stages.size(), 4u) << "every level kept";
  std::map<std::string, std::pair<double, double>> errors;
  for (const std::string& stage : stages)
  {
    const FeatureErrors e = featureErrors(out, stage, tubes);
    errors[stage] = {e.bump, e.swelling};
    std::cout << stage << ": bump " << e.bump << " mm, swelling " << e.swelling << " mm\n";
  }
  // The rigid correspondence (arc length) cannot bring the swellings together: the control.
  EXPECT_GT(errors["rigid"].second, 3.0);
  // No level makes a feature's transfer error larger than the stage before it, beyond the
  // measure's resolution (one landmark spacing: the feature's landmark is the nearest one).
  for (size_t s = 1; s < stages.size(); ++s)
  {
    EXPECT_LE(errors[stages[s]].first, errors[stages[s - 1]].first + spacing) << stages[s];
    EXPECT_LE(errors[stages[s]].second, errors[stages[s - 1]].second + spacing) << stages[s];
  }
  EXPECT_LE(errors[stages.back()].first, 3.0) << "bump, mm";
  EXPECT_LE(errors[stages.back()].second, 3.0) << "swelling, mm";
  // Every subject the same way round: each bump's landmark in the same half of the domain.
  vtkSmartPointer<vtkPolyData> grid = readSurface(out + "/corresponded/" + ids[0] + ".vtp");
  vtkDataArray* uv = grid->GetPointData()->GetArray(arrays::CylindricalCoordinates);
  ASSERT_NE(uv, nullptr);
  const double h = summary["meanLength"].get<double>();
  const std::vector<Corresponded> final = stageFiles(stages.back());
  std::set<bool> halves;
  bool bumpFirst = false;
  for (int i = 0; i < spec.count; ++i)
  {
    Eigen::Index k = 0;
    (final[i].input.rowwise() - bumps[i].transpose()).rowwise().squaredNorm().minCoeff(&k);
    bumpFirst = uv->GetComponent(k, 1) < 0.5 * h;
    halves.insert(bumpFirst);
  }
  EXPECT_EQ(halves.size(), 1u) << "some subjects have their bump at the other end";
  // The end orders as summary.json reports them: turned round where the preparation's rule
  // started at the end the model does not start at, each with a clear margin.
  for (int i = 0; i < spec.count; ++i)
  {
    const nlohmann::json& order = summary["subjects"][ids[i]]["endOrder"];
    const bool ruleStartsAtBump = !tubes[i].bumpEndUp;
    EXPECT_EQ(order["turned"].get<bool>(), ruleStartsAtBump != bumpFirst) << ids[i];
    EXPECT_TRUE(order["clear"].get<bool>()) << ids[i];
    EXPECT_GT(order["margin"].get<double>(), 0.1) << ids[i];
  }
  // Nothing to warn of but, where a level used all its iterations, that it did not converge.
  std::vector<std::string> warnings;
  for (const auto& w : summary["warnings"])
  {
    if (w.get<std::string>().rfind("the optimization did not converge: ", 0) != 0)
    {
      warnings.push_back(w.get<std::string>());
    }
  }
  EXPECT_TRUE(warnings.empty()) << summary["warnings"].dump();
  EXPECT_EQ(summary["warnings"].size() - warnings.size(),
            summary["stagesAtIterationLimit"].empty() ? 0u : 1u);
}
