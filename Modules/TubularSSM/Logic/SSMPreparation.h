#pragma once

// The per-subject stage of TubularSSM: read, segment (images), repair handles (closed surfaces),
// mirror left subjects, open at both ends, parameterize. A pure function of the subject's file
// and the settings, cached in the output folder under a digest of both.

#include "Core/Progress.h"
#include "Mesh/TriangleMesh.h"
#include "Parameterization/CylindricalMap.h"
#include "SSMSubjects.h"

#include <nlohmann/json.hpp>

#include <string>

namespace tubular::ssm
{

struct PreparationSettings
{
  std::string method = "stretch"; // stretch | conformal
  int label = 0;                  // label maps: 0 takes the label with the most voxels
  std::string inputKind = "auto"; // auto | labelmap | ct
  double threshold = 700.0;       // CT: the bone preset's lower threshold (HU)
  double openingRadius = 0.0;     // mm, 0: automatic
  double repairResolution = 0.0;  // mm, 0: a tenth of the smallest extent, at most 0.5 mm
  /// The settings as canonical text (part of the cache key).
  std::string text() const;
};

struct PreparedSubject
{
  std::string id;
  bool ok = false;
  std::string problem; // why the subject is skipped
  /// The prepared tube in modelling coordinates: RAS mm, mirrored (x -> -x) when `mirrored`.
  TriangleMesh mesh;
  CylindricalMap map;
  bool mirrored = false;
  nlohmann::json report;
  bool fromCache = false;
  std::string key;
};

/// The cache key of a subject: its content digest, its side and end points, the settings.
std::string preparationKey(const SubjectRecord& subject, const PreparationSettings& settings);

/// Prepares one subject, or takes it from `cacheFolder` (may be "": no cache) when an entry with
/// the same key is there; a new result (also a failure) is written there. Never throws for a bad
/// subject: `ok` is false and `problem` names the file and what is wrong.
PreparedSubject prepareSubject(const SubjectRecord& subject, const PreparationSettings& settings,
                               const std::string& cacheFolder, int threads = 1);

/// Repairs a closed surface with handles: voxelized at `resolution` mm (0: a tenth of its
/// smallest extent, at most 0.5 mm) and extracted again (closing, cavities filled, the largest
/// component). Adds "repair" (voxel size, mean and largest distance to the input, mm) to
/// `report`. The extracted surface is decimated back to the input's triangle count when it has
/// more (`decimate` false keeps it as extracted, for comparison).
TriangleMesh repairClosedSurface(const TriangleMesh& mesh, double resolution,
                                 nlohmann::json& report, bool decimate = true);

/// The prepared surface back in the subject's input coordinates (mirrored back, RAS).
TriangleMesh inputCoordinates(const PreparedSubject& subject);

} // namespace tubular::ssm
