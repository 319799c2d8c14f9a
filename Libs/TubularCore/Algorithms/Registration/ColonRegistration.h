#pragma once

// Prone-supine registration of two colons on their cylindrical maps: a map from the source
// scan's cylinder to the target's, periodic in the angle and monotone along the colon.
//
// Method. Each scan's wall is read as an image over (angle, distance along the centreline in
// mm): the wall's distance from the centreline over the mean radius there (distension-free), in
// which haustral folds are crescents across, the teniae lines along and polyps blobs. These move
// with the wall from one scan to the other, while the centreline's course, the stretch along the
// colon, the twist about it and the distension do not; so
//  1. along and around at once, coarsely (rings every 2 mm, 48 angles): a dynamic time warping
//     whose states are a source ring, a target ring and a turn, the cost of a state the squared
//     difference of the whole rings under that turn; slopes 1/2 to 2, the turn changing by at
//     most one angle per step at a cost (the twist), any turn at the start (the roll; a patient
//     turned over is half a turn), ends free within a tenth of the colon; both directions of the
//     target are tried (a scan's first end may be the other's last). The three teniae make turns
//     a third apart look alike; compared whole, each third's own folds decide, since one warp
//     cannot move every third's folds onto another third's at once. (Aligning along first with
//     a turn-free ring description, then the turn per window, took the wrong third under a
//     stretch or a roll: a free warp fits any third's folds almost as well.)
//  2. made exact at the full resolution: the whole rings under that turn warped again, and in
//     windows along the colon the circular cross-correlation of the images gives a turn per
//     window near the coarse one, chosen by a dynamic programme that lets it change slowly;
//  3. a smooth, one-to-one refinement: the cylinder's B-spline reparameterization of the shape
//     model (Spline/Reparameterization.h: periodic, ends on their circles) composed before the
//     coarse map, fitted coarse to fine to the images' squared difference with the Dirichlet
//     energy of the displacement as regularizer, each level's fold check keeping it one to one.
// Quality: the correlation of the two images once registered (over the wall both hold), and the
// coarse alignment's contrast against the target read from its other end; unrelated colons,
// whose folds line up in neither direction, are reported as a poor match.

#include "Core/Progress.h"
#include "Mesh/TriangleMesh.h"
#include "Parameterization/CylindricalMap.h"

#include <Eigen/Core>

#include <memory>
#include <string>
#include <vector>

namespace tubular
{

struct ColonRegistrationOptions
{
  /// Samples around the wall, and along it (mm between rings).
  int around = 96;
  double axialStep = 1.0;
  /// Refinement levels of the B-spline (0: coarse alignment only).
  int levels = 3;
  /// Weight of the displacement's Dirichlet energy against the images' difference.
  double smoothness = 0.02;
  /// Below this correlation, or this contrast, the result is called a poor match.
  double poorMatchCorrelation = 0.4;
  double poorMatchContrast = 0.1;
  ProgressCallback progress;
};

/// One segment of a colon (an open tube and its map onto the cylinder). A colon collapsed in
/// places is several, in order along the colon (either end first each: the registration turns
/// them to face each other); the gaps between them hold no wall.
struct ColonSurfacePiece
{
  const TriangleMesh* mesh = nullptr;
  const CylindricalMap* map = nullptr;
};

/// Where a source point lands on the target: the target segment and its map coordinates.
struct ColonMappedPoint
{
  int piece = 0;
  Eigen::Vector2d coordinates = Eigen::Vector2d::Zero(); // (angle, axial) of that segment's map
  /// On wall both scans hold (not beyond either's ends).
  bool inside = false;
  /// In a stretch collapsed in the target (between two of its segments): mapped to the nearer
  /// end of the gap, where the wall is seen again.
  bool inGap = false;
};

struct ColonRegistrationStatistics
{
  double features = 0.0, axial = 0.0, angular = 0.0, refinement = 0.0; // seconds
  int refinementEvaluations = 0;
};

class ColonRegistration
{
public:
  ColonRegistration();
  ~ColonRegistration();
  ColonRegistration(ColonRegistration&&) noexcept;
  ColonRegistration& operator=(ColonRegistration&&) noexcept;

  /// The target map coordinates (angle in [0, 2 pi), axial in [0, h]) of source map coordinates.
  /// `inside` (when given) tells whether the point lies on wall both scans hold (not beyond
  /// either's ends).
  Eigen::Vector2d map(double angle, double axial, bool* inside = nullptr) const;
  /// The same from segment `piece` of the source; `inside` is false in a target gap.
  ColonMappedPoint mapPoint(int piece, double angle, double axial) const;

  /// The target's first end is the source's last (its axial direction runs the other way).
  bool reversed() const { return reversed_; }
  /// Where the source's first end lies on the target (mm along the target's centreline; the
  /// axial offset) and the mean turn from the source's angle to the target's (radians, in
  /// (-pi, pi]), with the turn's range along the colon (the twist found).
  double axialOffset() const { return axialOffset_; }
  double angularOffset() const { return angularOffset_; }
  double twistRange() const { return twistRange_; }
  /// The correlation of the two registered wall images, and the mean difference of the wall's
  /// distance from the centreline once registered (mm).
  double correlation() const { return correlation_; }
  double meanResidual() const { return meanResidual_; }
  bool poorMatch() const { return poorMatch_; }
  /// How much better the coarse alignment fits than the best alignment of the target read from
  /// its other end (its cost there over its cost here, less 1). The other direction has the same
  /// freedom and shares no structure with the source, so it is what the alignment scores on
  /// structure it only made up: colons that share their folds score 0.2 and more on the
  /// phantoms, unrelated ones near 0.
  double contrast() const { return contrast_; }
  /// The correlation after the coarse alignment alone.
  double coarseCorrelation() const { return coarseCorrelation_; }
  /// Lengths of the two centrelines (mm).
  double sourceLength() const;
  double targetLength() const;
  /// The smallest Jacobian determinant of the refinement (positive: one to one).
  double minimumJacobian() const { return minimumJacobian_; }
  const ColonRegistrationStatistics& statistics() const { return statistics_; }

  /// The wall images the registration compared (around x rings, a ring every wallStep() mm along
  /// each centreline from its first end): the wall's distance from the centreline over the mean
  /// there, less 1, less what changes slowly along (folds negative, polyps negative).
  const Eigen::MatrixXd& sourceWall() const;
  const Eigen::MatrixXd& targetWall() const;
  double wallStep() const;

  /// Where a segment's map coordinates lie in the scan's wall image: (image angle, mm along the
  /// scan from its first end, gaps included).
  Eigen::Vector2d sourceImagePosition(int piece, double angle, double axial) const;
  Eigen::Vector2d targetImagePosition(int piece, double angle, double axial) const;
  /// The map between the wall images: source (image angle, mm) to the target's.
  Eigen::Vector2d mapImage(double angle, double arc) const;
  /// Whether the wall image holds wall (not a gap) at that many mm along the scan.
  bool sourceHolds(double arc) const;
  bool targetHolds(double arc) const;

  /// Distance along the scan (mm from its first end, gaps included: the wall images' length) of
  /// a segment's map coordinate.
  double sourceArcLength(double axial, int piece = 0) const;
  double targetArcLengthOf(double axial, int piece = 0) const;

private:
  friend ColonRegistration registerColons(const std::vector<ColonSurfacePiece>&,
                                          const std::vector<ColonSurfacePiece>&,
                                          const ColonRegistrationOptions&);
  struct Data;
  std::unique_ptr<Data> data_;
  bool reversed_ = false, poorMatch_ = false;
  double axialOffset_ = 0.0, angularOffset_ = 0.0, twistRange_ = 0.0;
  double correlation_ = 0.0, coarseCorrelation_ = 0.0, meanResidual_ = 0.0;
  double minimumJacobian_ = 1.0, contrast_ = 0.0;
  ColonRegistrationStatistics statistics_;
};

/// Registers the source colon to the target. Both maps must be one to one with the cylinder
/// (CylParam's); the meshes open tubes. Throws InvalidInputError for a tube too short to hold
/// folds (under 100 mm) and CancelledError when the progress callback throws it.
ColonRegistration registerColons(const TriangleMesh& source, const CylindricalMap& sourceMap,
                                 const TriangleMesh& target, const CylindricalMap& targetMap,
                                 const ColonRegistrationOptions& options = {});
/// The same for colons in segments (each scan's in order along the colon; the meshes and maps
/// must outlive the call only).
ColonRegistration registerColons(const std::vector<ColonSurfacePiece>& source,
                                 const std::vector<ColonSurfacePiece>& target,
                                 const ColonRegistrationOptions& options = {});

/// Where a point near the source surface lies in its map: (angle, axial) of the nearest surface
/// point. Holds a search tree over the mesh (which must outlive it).
class MapPointLocator
{
public:
  MapPointLocator(const TriangleMesh& mesh, const CylindricalMap& map);
  ~MapPointLocator();
  /// (angle, axial) and the distance from the point to the surface (mm).
  Eigen::Vector2d locate(const Eigen::Vector3d& point, double* distance = nullptr) const;

private:
  struct Tree;
  std::unique_ptr<Tree> tree_;
  const TriangleMesh& mesh_;
  const CylindricalMap& map_;
};

} // namespace tubular
