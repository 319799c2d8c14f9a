// Benchmark: the permutation tests of group differences at the thesis' size: 88 subjects x 4000
// landmarks x 10,000 permutations, unpaired (44 vs 44) and paired (44 pairs). The reference,
// measured in the same run: the statistic of one labelling computed from scratch at every
// landmark, times the number of labellings (testing one permutation after another).
// Target: each test <= 60 s.
//
// Usage: GroupTestsBenchmark [subjects = 88] [landmarks = 4000] [permutations = 10000]
#include "BenchmarkSupport.h"
#include "Core/Random.h"
#include "Statistics/GroupTests.h"

#include <Eigen/Core>

#include <cmath>
#include <cstdio>
#include <cstdlib>

using namespace tubular;
using tubular::benchmark::peakMemoryGB;
using tubular::benchmark::Stopwatch;

int main(int argc, char** argv)
{
  const int count = argc > 1 ? std::atoi(argv[1]) : 88;
  const int landmarks = argc > 2 ? std::atoi(argv[2]) : 4000;
  const int permutations = argc > 3 ? std::atoi(argv[3]) : 10000;
  Random random(1);
  const auto gaussian = [&] { return random.gaussian(); };
  std::vector<stats::LandmarkSet> subjects;
  for (int i = 0; i < count; ++i)
  {
    stats::LandmarkSet p = stats::LandmarkSet::NullaryExpr(landmarks, 3, gaussian);
    if (i < count / 2)
    {
      p.topRows(landmarks / 10).col(0).array() += 1.0; // a difference on a tenth of the surface
    }
    subjects.push_back(p);
  }
  std::vector<char> labels(count, 0);
  std::fill(labels.begin(), labels.begin() + count / 2, 1);
  std::printf("%d subjects, %d landmarks, %d permutations\n", count, landmarks, permutations);

  // The reference: the statistic for one labelling at every landmark, from scratch, times
  // m + 1 (what testing one labelling after another would cost).
  Stopwatch referenceTime;
  double check = 0.0;
  const int repeats = 20;
  for (int r = 0; r < repeats; ++r)
  {
    check += stats::hotellingUnpaired(subjects, labels).sum();
  }
  const double reference = referenceTime.seconds() / repeats * (permutations + 1.0);
  std::printf("reference check %.6g\n", check);

  stats::PermutationSettings settings;
  settings.permutations = permutations;
  Stopwatch unpairedTime;
  const stats::GroupTest unpaired = stats::unpairedTest(subjects, labels, settings);
  const double unpairedSeconds = unpairedTime.seconds();
  const stats::FalseDiscoveryRate fdr = stats::benjaminiHochberg(unpaired.p, 0.05);

  std::vector<stats::LandmarkSet> x(subjects.begin(), subjects.begin() + count / 2),
      y(subjects.begin() + count / 2, subjects.begin() + 2 * (count / 2));
  Stopwatch pairedTime;
  const stats::GroupTest paired = stats::pairedTest(x, y, settings);
  const double pairedSeconds = pairedTime.seconds();
  const stats::FalseDiscoveryRate pairedFdr = stats::benjaminiHochberg(paired.p, 0.05);

  std::printf("unpaired: %.2f s (%d of %d landmarks significant, %d with a true difference)\n",
              unpairedSeconds, fdr.discoveries, landmarks, landmarks / 10);
  std::printf("paired:   %.2f s (%d significant)\n", pairedSeconds, pairedFdr.discoveries);
  std::printf("reference (one labelling at a time, x %d): %.2f s; ratio unpaired / reference "
              "%.3f\n",
              permutations + 1, reference, unpairedSeconds / reference);
  std::printf("peak memory %.2f GB\n", peakMemoryGB());
  const bool met = unpairedSeconds <= 60.0 && pairedSeconds <= 60.0;
  std::printf("%s (target: each test <= 60 s)\n", met ? "targets met" : "TARGETS MISSED");
  return met ? 0 : 1;
}
