#pragma once

// Phantom populations written as the files users have: a folder of label maps with its
// subject table, for the demo, the tests and the benchmarks.

#include "Phantoms/CTPhantoms.h"

#include <string>
#include <vector>

namespace tubular
{

/// Writes `count` clavicle-like label maps (<id>.nrrd, int16, 1 = bone) and subjects.csv
/// (id,side,group,pair) into `folder` (created when missing). Returns the subjects.
std::vector<phantoms::ClavicleSubject> writeClaviclePopulation(const std::string& folder, int count,
                                                               double spacing,
                                                               std::uint64_t seed = 7);

} // namespace tubular
