#pragma once

// From an image to a clean surface: select voxels, clean the mask, extract, smooth, decimate and
// open. Each step is optional. The voxel work is done by ITK behind MaskFilters.h; this header
// and its translation unit see VTK and the algorithms but no ITK.

#include "Core/Progress.h"
#include "Mesh/Handles.h"
#include "Mesh/MeshTopology.h"
#include "Segmentation/VoxelMask.h"

#include <vtkSmartPointer.h>

#include <array>
#include <limits>
#include <optional>
#include <string>
#include <vector>

class vtkImageData;
class vtkMatrix4x4;
class vtkPolyData;

namespace tubular
{

using RasPoint = std::array<double, 3>;

struct SegmentationSettings
{
  /// Label-map input: the voxels whose value is one of these. When empty, the voxels with
  /// lower <= value <= upper are selected.
  std::vector<int> labels;
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  /// With Component::LargestInside: keep also every other inside component of at least this
  /// volume (mm^3), as the air segments of a colon that collapsed in places; each is opened at
  /// its own two ends, and they are ordered along the colon by their nearest ends. 0: only the
  /// largest.
  double segmentMinimumVolume = 0.0;
  /// Electronic cleansing of tagged fluid (CT colonography): voxels at or above this value (HU)
  /// that lie within `fluidBandVoxels` of the selection along an image axis, and everything
  /// connected to them above it, join the selection, with the band of in-between values where
  /// the selection meets them on opposite sides (the partial volume of an air-fluid level).
  /// Unset: no cleansing.
  std::optional<double> taggedFluidLower;
  int fluidBandVoxels = 2;
  /// Clip to a RAS box (xmin, xmax, ymin, ymax, zmin, zmax) before anything else.
  std::optional<std::array<double, 6>> clipBox;
  /// Remove components smaller than this many voxels (0 or 1 keeps all).
  size_t minimumComponentVoxels = 0;
  /// n dilations followed by n erosions.
  int closingIterations = 0;
  enum class Component
  {
    All,           // keep every component
    Largest,       // the largest component
    LargestInside, // the largest one not touching the image border (air inside the body)
    Seed           // the one containing seedPoint
  };
  Component component = Component::Largest;
  std::optional<RasPoint> seedPoint;
  /// Fill holes inside the object (cavities) so that it has a single outer surface.
  bool fillCavities = true;
  /// How parts that meet only along an edge or at a corner are made manifold.
  ManifoldRepair repair = ManifoldRepair::Fill;
  /// Smoothing strength in [0, 1] (0: none), as 3D Slicer's smoothing factor.
  double smoothing = 0.0;
  /// Decimate towards this many triangles (0: keep all), keeping the topology and the triangles
  /// well shaped (decimateMesh).
  long long targetTriangles = 0;
  enum class Opening
  {
    None,          // keep the closed surface
    FarthestEnds,  // open at the two ends of a tube-like mask (tubeEndCentres)
    PrincipalAxis, // open at the two extremities along the principal axis
    Points         // open at openingPoints
  };
  Opening opening = Opening::None;
  std::optional<std::array<RasPoint, 2>> openingPoints;
  /// Geodesic radius (mm) of each opening; 0 chooses one from the surface's size.
  double openingRadius = 0.0;
  /// When the surface is to be opened into a tube: mend its handles and touching sheets first
  /// (Segmentation/SurfaceRepair.h) instead of refusing it.
  bool repairHandles = true;
};

/// Defaults for a CT colonography lumen: air below -800 HU and tagged fluid from +200 HU with
/// the air-fluid band between them (electronic cleansing), the largest component inside the
/// body and every other of at least 20 mL (the segments of a colon that collapsed in places;
/// or the seeded one), parts touching only diagonally separated, light smoothing, each segment
/// opened at its two ends.
SegmentationSettings colonLumenSettings();
/// Defaults for an elongated bone in CT (§5.2): above 700 HU, components under 50 voxels
/// removed, ten dilations and erosions, the largest component, opened at the extremities of its
/// principal axis.
SegmentationSettings boneSettings();
/// Defaults for a label map: the given labels, the largest component, closed surface.
SegmentationSettings labelMapSettings(std::vector<int> labels);

struct SegmentationStep
{
  std::string name;
  double seconds = 0.0;
  std::string detail; // e.g. voxel counts
};

struct SegmentationResult
{
  vtkSmartPointer<vtkPolyData> surface; // RAS millimetres, normals out of the object
  size_t selectedVoxels = 0;            // by the threshold or labels
  size_t fluidVoxels = 0;               // tagged fluid added by the cleansing
  size_t fluidBandVoxels = 0;           // of the air-fluid band added with it
  size_t componentCount = 0;            // of the selection, after small ones were removed
  size_t voxels = 0;                    // in the final mask
  std::vector<SegmentationStep> steps;
  TopologyReport topology;         // of the returned surface
  std::vector<HandleLoop> handles; // of the closed surface, when it has handles
  /// The closed surface had handles (or touching sheets) and was repaired before it was opened:
  /// what, where and how far from the segmented surface (empty when not).
  std::string repair;
  /// The segments of a colon that fell into several (see segmentMinimumVolume), in colon order:
  /// the surface's cells carry their number (1, 2, ...) in the cell array Segment.
  struct Segment
  {
    int triangles = 0;
    std::array<RasPoint, 2> ends{}; // opening centres, in colon order
    double gapToNext = 0.0;         // mm from its second end to the next segment's first end
  };
  std::vector<Segment> segments;
  /// Centre of each boundary loop of the returned surface (in topology.boundaryLoopSizes order).
  std::vector<RasPoint> boundaryCentres;
  bool opened = false;
  std::array<RasPoint, 2> openingCentres{};
  double openingRadius = 0.0;
  size_t nonFiniteVoxels = 0; // NaN or infinite voxels of the image (never selected)
  /// What the user should know about the input: NaN voxels (how many, where).
  std::vector<std::string> warnings;

  /// Steps with their times, the topology, and where handles or extra boundaries are.
  std::string report() const;
};

/// Runs the pipeline on a scalar 3D image (origin 0, spacing 1; `ijkToRas` places it). Throws
/// InvalidInputError for a bad image or settings (a 2D image, no voxel selected, an empty label,
/// a seed outside the image or the selection) and TopologyError when the surface cannot be
/// opened into a tube (the message says where the handles are).
SegmentationResult segmentImage(vtkImageData* image, vtkMatrix4x4* ijkToRas,
                                const SegmentationSettings& settings,
                                const ProgressCallback& progress = {});

/// One row of a threshold comparison (§5.2): the same pipeline with another lower threshold.
struct ThresholdCandidate
{
  double lower = 0.0;
  SegmentationResult result; // surface empty when the run failed
  std::string problem;       // why it failed, or why it is not a valid tube
};

/// Runs the pipeline once per lower threshold (the upper one and the other settings as given)
/// and reports each; failures are recorded, not thrown.
std::vector<ThresholdCandidate> compareThresholds(vtkImageData* image, vtkMatrix4x4* ijkToRas,
                                                  const SegmentationSettings& settings,
                                                  const std::vector<double>& lowers,
                                                  const ProgressCallback& progress = {});

} // namespace tubular
