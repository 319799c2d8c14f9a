#pragma once

// Phantom populations written as the files users have: a folder of label maps with its
// subject table, for the demo, the tests and the benchmarks.

#include "Phantoms/CTPhantoms.h"
#include "Phantoms/FeatureTubes.h"

#include <string>
#include <vector>

namespace tubular
{

/// Writes `count` clavicle-like label maps (<id>.nrrd, int16, 1 = bone) and subjects.csv
/// (id,side,group,pair) into `folder` (created when missing). Returns the subjects.
std::vector<phantoms::ClavicleSubject> writeClaviclePopulation(const std::string& folder, int count,
                                                               double spacing,
                                                               std::uint64_t seed = 7);

/// Writes the tubes of featureTubePopulation(spec) as tube-<k>.vtp surfaces (LPS, k from 01),
/// subjects.csv (id,group: "A", "B", ... by swelling height) and features.csv (id, the bump's
/// top and the swelling's crest as LPS "x y z", length mm, bump at and swelling at as fractions
/// of the length from the bump's end, bump end up) into
/// `folder` (created when missing). Returns the tubes in the order of their ids.
std::vector<phantoms::FeatureTube>
writeFeatureTubePopulation(const std::string& folder, const phantoms::FeatureTubeSpec& spec);

/// The id writeFeatureTubePopulation() gives tube `index` (0-based) of `count`.
std::string featureTubeId(int index, int count);

} // namespace tubular
