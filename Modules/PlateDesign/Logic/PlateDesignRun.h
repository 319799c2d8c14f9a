#pragma once

// The PlateDesign run, plain C++ behind vtkPlateDesignLogic: the region of contact (ROC) on the
// mean of a TubularSSM model, the ROC of every subject through the correspondence, rigid
// alignment, k-means for every plate count, solid plates, and the output folder.

#include "Core/Progress.h"
#include "IO/ShapeModelFolder.h"
#include "Plates/PlateClustering.h"

#include <vtkSmartPointer.h>

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

class vtkPolyData;

namespace tubular::platedesign
{

/// Exactly one of the three.
struct RegionSpec
{
  /// angle0, angle1 (radians; angle0 > angle1 wraps across the seam), axial0, axial1
  /// (fractions of h).
  std::optional<std::array<double, 4>> box;
  std::string mask;      // a point array of model.vtp: non-zero = inside
  std::string curvePath; // a closed markups curve (.mrk.json) drawn on the mean
};

/// The landmarks of the mean inside the region, sorted. Throws InvalidInputError naming the
/// input for no region, two regions, a bad box, a missing array, a curve of fewer than 3
/// points, or fewer than 10 landmarks inside.
std::vector<int> selectRegion(const ShapeModelFolder& model, const RegionSpec& region);

/// The ROC's triangles of the mean (those with three landmarks inside), renumbered to the
/// region's order and facing away from the bone.
Faces regionFaces(const ShapeModelFolder& model, const std::vector<int>& region);

struct DesignSettings
{
  RegionSpec region;
  int plates = 4;     // the plate count of clusters.csv and the solids
  int maxPlates = 20; // fit.csv covers 1 .. maxPlates (clipped to the subjects)
  int restarts = 10;
  std::uint64_t seed = 1;
  double thickness = 2.0; // mm
  double gap = 0.0;       // mm between bone and plate
  bool pictures = true;
  ProgressCallback progress;
  std::function<bool()> keepGoing;
};

struct DesignResult
{
  /// Pictures that could not be drawn, and why.
  std::vector<std::string> picturesNotDrawn;
  std::vector<int> region;
  std::vector<plates::Clustering> clusterings; // n_t = 1 .. max
  int chosen = 0;                              // index into clusterings (plates - 1)
  /// Out of sample: each subject fitted to the plates designed without it (n_t = 1 .. n - 1).
  std::vector<plates::LeaveOneOutFit> leaveOneOut;
  vtkSmartPointer<vtkPolyData> plateSet;       // every template, cell array PlateId (RAS)
  std::vector<std::string> ids;
  std::string report;
};

/// A plate as its picture shows it: on the mean of its own cluster's subjects (the bone it was
/// designed for), the template moved rigidly onto that mean's region and then outward along
/// the region's mean normal until every vertex lies at least `gap` outside the bone.
struct PlateOnBone
{
  TriangleMesh bone;  // the cluster's mean surface (model frame, RAS)
  TriangleMesh plate; // the template placed (its inner surface)
  double smallestClearance = 0.0; // mm, the least signed distance of a plate vertex to the bone
};
PlateOnBone plateOnClusterMean(const ShapeModelFolder& model, const std::vector<int>& members,
                               const std::vector<int>& region, const Faces& regionFaces,
                               const plates::Patch& centre, double gap);

/// Checks everything that can be checked before work (the model folder, the region, the
/// plate counts, the output folder, a display when pictures are asked for); throws
/// InvalidInputError naming the input. Then designs the plates and writes `outputFolder`
/// (new, empty, or written by PlateDesign before) through a temporary folder renamed at the
/// end: a failed run leaves the folder as it was.
DesignResult designPlates(const std::string& modelFolder, const DesignSettings& settings,
                          const std::string& outputFolder, const std::string& commandLine = "");

} // namespace tubular::platedesign
