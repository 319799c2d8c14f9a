#pragma once

#include "Mesh/TriangleMesh.h"

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <vector>

namespace tubular::phantoms
{

/// A sessile polyp of the detection phantom: a spherical cap on the wall.
struct SessilePolyp
{
  double position = 0.0; // along the centreline, in [0, 1]
  double angle = 0.0;    // around it, radians
  double size = 0.0;     // diameter of its base on the wall (mm)
  double height = 0.0;   // of its top above the wall (mm)
  bool nextToFold = false;
  Eigen::Vector3d top = Eigen::Vector3d::Zero(); // RAS mm, the point farthest into the lumen
};

/// A colon for computer-aided detection: the winding colon centreline, three teniae coli
/// (ridges along the colon 120 degrees apart), haustral folds as crescents between neighbouring
/// teniae at irregular spacing (each third of the circumference its own), and sessile polyps of
/// `minimumSize` to `maximumSize` at seeded places, some next to a fold.
struct DetectionColonSpec
{
  int vertexCount = 120000;
  double length = 600.0; // mm
  double radius = 20.0;  // mm
  int polyps = 8;
  double minimumSize = 4.0, maximumSize = 12.0; // mm
  /// Of the polyps, the share placed with its base 1 to 2 mm from a fold's foot.
  double nextToFoldShare = 0.35;
  double foldHeight = 4.5;     // mm, at the middle of a crescent
  double foldHalfWidth = 2.2;  // mm, of its Gaussian profile along the colon
  double foldSpacing = 26.0;   // mm, mean; each gap drawn from 0.65 to 1.35 of it
  double teniaHeight = 1.2;    // mm
  double teniaHalfWidth = 3.5; // mm
  std::uint64_t seed = 1;
};

struct DetectionColonPhantom
{
  TriangleMesh mesh; // an open tube
  std::vector<SessilePolyp> polyps;
  /// Fold crests: (position along the centreline in [0, 1], the third of the circumference).
  std::vector<std::pair<double, int>> folds;
  double teniaAngle = 0.0; // of the first tenia; the others at +-120 degrees
};

/// The detection phantom's wall in its own coordinates (theta around, s along in [0, 1] of
/// spec.length): its teniae, folds and polyps (their tops unset), drawn from spec.seed. The
/// registration phantoms place this one material colon in two scans.
struct ColonMaterial
{
  DetectionColonSpec spec;
  double teniaAngle = 0.0;
  std::vector<std::vector<double>> folds; // crests per third of the circumference, in s
  std::vector<SessilePolyp> polyps;
  /// Which third of the circumference theta lies in, and where in it (0 at one tenia, 1 at the
  /// next).
  int sector(double theta, double& within) const;
  /// How far the wall at (theta, s) stands in from the plain wall (mm): folds, teniae and the
  /// polyps' caps, polyp k's cap read at the footprint distance polypDistance(k) (mm).
  double inward(double theta, double s, const std::function<double(size_t k)>& polypDistance) const;
};
ColonMaterial colonMaterial(const DetectionColonSpec& spec);

/// Deterministic for a given spec; the same spec with another vertexCount is the same colon
/// meshed at another resolution.
DetectionColonPhantom detectionColonPhantom(const DetectionColonSpec& spec);

} // namespace tubular::phantoms
