#pragma once

#include "Core/Progress.h"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace tubular::phantoms
{

/// A scalar image as plain data: voxel (i, j, k) is values[i + size[0] * (j + size[1] * k)],
/// and ijkToRas places voxel centres in RAS millimetres.
struct VoxelImage
{
  std::array<int, 3> size{};
  Eigen::Matrix4d ijkToRas = Eigen::Matrix4d::Identity();
  std::vector<std::int16_t> values;
};

/// Hounsfield units of the phantom tissues.
namespace hu
{
constexpr double kAir = -1000.0;
constexpr double kFat = -100.0;
constexpr double kSoftTissue = 40.0;
constexpr double kCancellousBone = 300.0;
constexpr double kMarrow = 250.0;
constexpr double kCorticalBone = 1200.0;
} // namespace hu

struct CTColonSpec
{
  std::array<int, 3> size{512, 512, 532};
  std::array<double, 3> spacing{0.78, 0.78, 0.8};
  /// RAS directions of the i, j and k axes (columns of an orthonormal matrix; a mirrored
  /// frame is allowed). The anatomy is laid out along the grid, as a patient in the scanner.
  Eigen::Matrix3d direction = Eigen::Matrix3d::Identity();
  double colonLength = 1000.0; // mm along the centreline
  double radius = 22.0;        // mm, lumen radius between folds
  bool folds = true;
  double foldSpacing = 30.0; // mm between haustral folds
  double foldDepth = 0.25;   // fraction of the radius
  double foldWidth = 2.5;    // mm, standard deviation of a fold's profile
  int polyps = 5;            // sessile polyps, 3 to 7 mm in radius
  int gasPockets = 6;        // small air pockets in the abdomen, apart from the colon
  double noise = 20.0;       // HU, standard deviation of the image noise
  /// Tagged fluid: residual fluid after oral contrast pools at the dependent side of the lumen,
  /// `fluidDepth` mm deep in each cross-section (0: none), at `fluidValue` HU, in the stretches
  /// of the colon listed in `fluidPools` (fractions of its length). The air-fluid level is flat
  /// in each cross-section and blurred over about one voxel (partial volume), which gives a thin
  /// band of soft-tissue values between air and fluid.
  double fluidDepth = 0.0;
  double fluidValue = 600.0;
  std::vector<std::array<double, 2>> fluidPools = {{0.12, 0.45}, {0.6, 0.9}};
  /// Prone instead of supine: gravity points anterior (the fluid moves to the other side of the
  /// lumen) and the transverse colon sags anteriorly by `proneSag` mm.
  bool prone = false;
  double proneSag = 12.0;
  /// A poorly distended colon: stretches (fractions of its length) where the lumen has
  /// collapsed and holds no air, so that the air falls into several segments.
  std::vector<std::array<double, 2>> collapsed;
  std::uint64_t seed = 11;
};

/// A CT colonography-like volume: an elliptic body of soft tissue under a fat layer, a spine,
/// a winding air-filled colon (the colon phantom's centreline) with haustral folds and polyps,
/// a few separate gas pockets, air around the body, Gaussian noise. The wall is sharp (values
/// are sampled at voxel centres), so the thresholded lumen is the analytic one.
struct CTColonPhantom
{
  VoxelImage image;
  /// The colon centreline in RAS, cecum to rectum, sampled about every millimetre. The lumen is
  /// this polyline swept by a ball of radius `radius` (narrowed at folds, minus the polyps); its
  /// ends are closed by half balls.
  std::vector<Eigen::Vector3d> centreline;
  double radius = 0.0;
  std::vector<Eigen::Vector3d> polypCentres;
  std::vector<double> polypRadii;
  std::vector<Eigen::Vector3d> gasPocketCentres;
  std::vector<double> gasPocketRadii;
  /// Tagged fluid: the depth (0: none), the pooled stretches (index ranges of `centreline`), and
  /// the direction of gravity (RAS, unit): posterior supine, anterior prone.
  double fluidDepth = 0.0;
  std::vector<std::array<size_t, 2>> fluidPools;
  Eigen::Vector3d gravity = Eigen::Vector3d(0.0, -1.0, 0.0);
  /// The collapsed stretches as index ranges of `centreline`, in order.
  std::vector<std::array<size_t, 2>> collapsed;

  /// Height (mm) of a RAS point inside the lumen above the dependent bottom of the plain tube's
  /// cross-section through its nearest centreline point, and whether that cross-section holds
  /// fluid; a point is under fluid when it holds fluid and the height is below fluidDepth.
  double heightAboveBottom(const Eigen::Vector3d& ras, bool* pooled = nullptr) const;

  /// Signed distance (mm, negative inside) from a RAS point to the wall of the plain tube: the
  /// centreline swept by `radius`, without folds or polyps. With folds and polyps turned off,
  /// this is the exact distance to the lumen wall.
  double tubeWallDistance(const Eigen::Vector3d& ras) const;
};

/// Builds the phantom (deterministic for a given spec). Throws InvalidInputError when the colon
/// does not fit in the volume or would touch itself.
CTColonPhantom ctColonPhantom(const CTColonSpec& spec = {}, const ProgressCallback& progress = {});

struct CTBoneSpec
{
  std::array<int, 3> size{320, 140, 120};
  std::array<double, 3> spacing{0.5, 0.5, 0.6};
  Eigen::Matrix3d direction = Eigen::Matrix3d::Identity();
  double length = 140.0;        // mm along the bone's axis
  double radius = 7.0;          // mm, of the shaft
  double cortexThickness = 2.0; // mm
  double noise = 30.0;
  std::uint64_t seed = 5;
};

/// An elongated bone in soft tissue, S-shaped like a clavicle with swollen ends: a cortical
/// shell around marrow whose values lie below the bone thresholds, so that segmenting it needs
/// the interior closed, as for the clavicles of §5.2.
struct CTBonePhantom
{
  VoxelImage image;
  std::vector<Eigen::Vector3d> axis; // RAS, end to end
  std::vector<double> radii;         // outer radius at each axis point
  /// Signed distance (mm, negative inside) from a RAS point to the outer bone surface.
  double surfaceDistance(const Eigen::Vector3d& ras) const;
};

CTBonePhantom ctBonePhantom(const CTBoneSpec& spec = {});

/// One subject of a clavicle-like population: an S-shaped elongated bone with swollen ends as a
/// label map (1 inside, 0 outside), with three known modes of variation.
struct ClavicleSpec
{
  /// Mode coefficients in standard deviations: length (140 mm, SD 8 mm), S-bend amplitude
  /// (12 % of the length, SD 25 % of it) and shaft radius (7 mm, SD 0.6 mm).
  std::array<double, 3> modes{0.0, 0.0, 0.0};
  /// 'R' or 'L': a left bone is the mirror image (x -> -x in RAS) of the right one.
  char side = 'R';
  /// Voxel size (mm); about 0.33 mm gives 60k surface vertices, 1 mm about 6k.
  double spacing = 1.0;
  /// Where the bone's middle lies (RAS mm) and a rotation of the bone about its long axis
  /// followed by one about the vertical (degrees), as subjects lie differently in the scanner.
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double roll = 0.0;
  double yaw = 0.0;
};

struct ClaviclePhantom
{
  VoxelImage image;                  // int16 labels
  std::vector<Eigen::Vector3d> axis; // RAS, from the medial (sternal) end to the lateral end
  std::vector<double> radii;
};

ClaviclePhantom claviclePhantom(const ClavicleSpec& spec);

/// `count` subjects, ids "clavicle-01", ...: individuals of two groups ("female", "male": the
/// males 1.5 SD longer on average), each with a right and a left bone (subjects 2k and 2k + 1,
/// pair k + 1) whose modes differ by 0.2 SD; modes otherwise standard normal (seeded).
struct ClavicleSubject
{
  std::string id;
  std::string group;
  int pair = 0;
  ClavicleSpec spec;
};
std::vector<ClavicleSubject> claviclePopulation(int count, double spacing, std::uint64_t seed = 7);

} // namespace tubular::phantoms
