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

/// Two scans of one material colon for prone-supine registration (Phantoms/RegistrationPhantoms.h),
/// with the whole case's differences: the prone on another centreline, stretched along by
/// +-15 %, twisted by +-35 degrees, distended by +-15 %, rolled by 120 degrees, the body turned
/// over, scanned from its other end, 8 % longer with its ends cut elsewhere, on its own mesh
/// (`vertices` for the supine, `proneVertices` for the prone: 0 for three quarters of the
/// supine's). Writes supine.vtk, prone.vtk (LPS) and the polyps both scans hold as
/// supine-polyps.mrk.json and prone-polyps.mrk.json (the same labels: the known answer) into
/// `folder` (created when missing). Returns the number of polyps. `collapsed`: the prone
/// collapsed over two stretches of 40 mm, each around one of the polyps, its surface in three
/// segments (cell array Segment, as TubularSegment writes a colon collapsed in places); the
/// prone's polyp file then leaves those two polyps out (it does not hold them).
int writeSupineProneScans(const std::string& folder, int vertices, int proneVertices = 0,
                          bool collapsed = false);

/// The id writeFeatureTubePopulation() gives tube `index` (0-based) of `count`.
std::string featureTubeId(int index, int count);

} // namespace tubular
