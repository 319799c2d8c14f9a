#pragma once

#include "Mesh/TriangleMesh.h"

#include <Eigen/Core>

#include <functional>
#include <string>
#include <vector>

namespace tubular
{

/// Per-vertex curvature of a surface at a chosen scale: a quadric fitted to the vertices within
/// `radius` mm (along the mesh) in the frame of the vertex normal, so that mesh noise and the
/// mesh's resolution do not count. Curvatures are signed towards `inward` (positive: the surface
/// bulges towards the side the normals point to).
struct SurfaceCurvature
{
  Eigen::VectorXd k1, k2; // k1 >= k2, 1/mm
  /// Koenderink's shape index (2/pi) atan2(k1 + k2, k1 - k2): +1 a cap, +0.5 a ridge, 0 a
  /// saddle, -0.5 a rut, -1 a cup; and curvedness sqrt((k1^2 + k2^2) / 2), 1/mm.
  Eigen::VectorXd shapeIndex, curvedness;
};
SurfaceCurvature surfaceCurvature(const TriangleMesh& mesh, const Eigen::MatrixX3d& normals,
                                  double radius);

/// Computer-aided detection of polyps on a colon surface (an open tube or a closed colon).
struct PolypDetectionOptions
{
    /// Candidates whose base measures more than 1 mm less are dropped (mm; the size is measured
  /// to about 1 mm): 6 mm is the size from which CT colonography reports polyps.
  double minimumSize = 6.0;
  /// 1 (fewer false candidates), 2 (default) or 3 (more polyps found, more false candidates).
  int sensitivity = 2;
  /// The scale of the curvature (mm, 0: automatic, 2.5 mm).
  double curvatureRadius = 0.0;
  std::function<void(double fraction, const std::string& stage)> progress;
};

struct PolypCandidate
{
  int topVertex = -1;
  Eigen::Vector3d top = Eigen::Vector3d::Zero();    // the point farthest into the lumen
  Eigen::Vector3d inward = Eigen::Vector3d::Zero(); // unit, into the lumen
  double size = 0.0;       // diameter of its base (mm), from the area it raises
  double height = 0.0;     // of its top above the surrounding wall (mm)
  double elongation = 1.0; // sqrt of the ratio of its base's principal moments
  double score = 0.0;      // 0 to 1
  std::vector<int> region; // vertices of its raised base
};

struct PolypDetection
{
  SurfaceCurvature curvature;
  /// Per vertex, 0 to 1: how cap-like and curved the wall is there.
  Eigen::VectorXd likelihood;
  /// In rank order (score, then size).
  std::vector<PolypCandidate> candidates;
  /// Cap-like regions looked at, and why the others were dropped.
  int regions = 0;
  int nearAnOpening = 0, elongated = 0, tooFlat = 0, tooSmall = 0, notIsolated = 0;
  /// Each dropped region's apex and why it was dropped.
  std::vector<std::pair<Eigen::Vector3d, std::string>> dropped;
  std::vector<std::pair<std::string, double>> stageSeconds;
};

/// Finds polyp candidates: the wall's curvature at the scale of polyps, cap-like regions of
/// enough curvedness grown from seeds, each measured against a quadric fitted to the wall around
/// it (its height, the diameter of the area it raises, how elongated that area is); haustral
/// folds and teniae (ridges: elongated, or not isolated), flat bumps and regions at the tube's
/// openings are dropped. Throws InvalidInputError for a surface that is not an orientable
/// manifold or has no faces.
PolypDetection detectPolyps(const TriangleMesh& mesh, const PolypDetectionOptions& options = {});

} // namespace tubular
