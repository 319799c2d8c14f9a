#pragma once

// Repair of the defects a segmentation leaves in a surface that should be a tube: handles
// (folds or bones that touch) and sheets that touch at an edge or a vertex. The inside of the
// surface is voxelized and extracted again; a tube (two boundary loops) is capped for that and
// opened again where its ends were. Shared by every module that takes a surface.

#include "Core/Progress.h"
#include "Mesh/MeshTopology.h"
#include "Mesh/TriangleMesh.h"
#include "Parameterization/TubeParameterization.h"

#include <Eigen/Core>

#include <string>
#include <vector>

class vtkPolyData;

namespace tubular
{

struct SurfaceRepairOptions
{
  enum class Method
  {
    /// Cut the handles of a manifold surface (exact away from them); voxelize anything else.
    Automatic,
    /// Voxelize the inside and extract it again (mends touching sheets too; moves the whole
    /// surface by about a voxel and costs time and memory in proportion to the bounding box).
    Voxel,
    /// Cut each handle along the shortest loop around it and close both sides (Mesh/Handles.h).
    Cut,
  };
  Method method = Method::Automatic;
  /// Voxel size (mm); 0: a tenth of the surface's smallest extent, at most 0.5 mm.
  double resolution = 0.0;
  /// Decimate the extracted surface back to the input's triangle count (the voxel grid is
  /// finer than most inputs, and a parameterization's cost grows faster than its size).
  bool decimate = true;
};

struct SurfaceRepairReport
{
  bool repaired = false;
  /// "cut" or "voxel".
  std::string method;
  /// What was wrong, e.g. "genus 3 (3 handles)" or "12 non-manifold edges".
  std::string defect;
  /// Where the handles of the input were (RAS mm), when that could be told (a manifold input).
  std::vector<Eigen::Vector3d> handles;
  /// The input's two boundary loops were capped for the repair and opened again.
  bool reopened = false;
  double voxelSize = 0.0; // voxel repair
  /// Length (mm) of each loop the handles were cut along (cut repair).
  std::vector<double> cutLengths;
  /// Repaired surface to input: mean and largest distance (mm) of its vertices.
  double meanDistance = 0.0;
  double maxDistance = 0.0;
  /// Input to repaired surface: a dropped part shows here.
  double inputToRepairedMeanDistance = 0.0;
  double inputToRepairedMaxDistance = 0.0;
  int inputComponents = 0;
  int droppedComponents = 0;
  int vertices = 0;          // of the repaired surface
  int verticesExtracted = 0; // before the decimation
  double seconds = 0.0;
  std::vector<std::string> warnings;

  /// The defect and where its handles were: "genus 1 (1 handle) (handle near (x, y, z) RAS)".
  std::string defectAndPlace() const;
  /// One line for a report: what was repaired, how, and how far the result lies from the input.
  std::string summary() const;
};

/// The defect of `topology` that the repair mends, as a phrase ("genus 1 (1 handle)", "3
/// non-manifold edges, 1 non-manifold vertex"), or "" when it has none or when the repair cannot
/// make a tube of it (one, or three or more, boundary loops of more than three edges).
std::string repairableDefect(const TopologyReport& topology);

/// Repairs a surface that is closed or has two boundary loops (loops of up to three edges, left
/// where sheets touch, are closed). Handles of a manifold surface are cut (exact elsewhere, and
/// local: a 900 mm colon does not need a voxel grid of its bounding box); touching sheets, and
/// the handles when the cut fails, are mended by voxelizing. Throws InvalidInputError for a grid
/// too large, TopologyError when an opened tube cannot be opened again.
TriangleMesh repairSurface(const TriangleMesh& mesh, const SurfaceRepairOptions& options,
                           SurfaceRepairReport& report, const ProgressCallback& progress = {});

/// Where the handles of `mesh` are: "near (x, y, z) RAS (a loop of L mm around it); ..." for a
/// manifold surface of genus > 0 (its boundary loops are capped to find them), "" otherwise.
std::string handleLocations(const TriangleMesh& mesh);

struct TubeRepairOptions
{
  /// Repair a surface with a defect the repair mends; false refuses it.
  bool enabled = true;
  SurfaceRepairOptions surface;
};

/// parameterizeTube() on a surface that may need a repair first: repaired (before it is opened,
/// so that a closed surface with handles opens at the given points), then parameterized; the
/// tube's inputVertex and inputFace then name the nearest vertex and face of `input`, and pins
/// and the seam start are moved to the repaired vertex nearest theirs. With the repair off a
/// surface it would mend is refused with the defect, where it is, and the remedy. A surface
/// still not a tube after the repair is refused with what is wrong and where.
TubeParameterization parameterizeRepairedTube(const TriangleMesh& input,
                                              const TubeParameterizationOptions& options,
                                              const TubeRepairOptions& repair,
                                              SurfaceRepairReport& report);

/// The repair settings from a parameter node's values: `repair` "false" turns it off (unset or
/// empty leaves it on), `voxelSize` in mm ("" or 0: automatic). Throws InvalidInputError.
TubeRepairOptions tubeRepairOptions(const char* repair, const char* voxelSize);

/// Records the repair on a model made from the repaired surface (field data SurfaceRepair);
/// nothing when nothing was repaired.
void recordRepair(vtkPolyData* model, const SurfaceRepairReport& report);

} // namespace tubular
