#pragma once

#include "Mesh/MeshConnectivity.h"
#include "Mesh/TriangleMesh.h"

#include <vector>

namespace tubular
{

/// Distances along edges (Dijkstra) from a set of sources with given initial distances.
/// `distance` has #V entries (infinity where unreachable); `previous` holds each vertex's
/// predecessor on its shortest path (-1 at sources and unreachable vertices). With targets set,
/// the search stops at the first settled target, returned in `reachedTarget`.
struct EdgeDistanceResult
{
  std::vector<double> distance;
  std::vector<int> previous;
  int reachedTarget = -1;
};

struct EdgeDistanceOptions
{
  /// Vertices never entered (unless they are targets); sources may be blocked.
  const std::vector<char>* blocked = nullptr;
  /// Vertices at which the search stops.
  const std::vector<char>* targets = nullptr;
  /// Largest distance of interest; vertices farther away are left at infinity.
  double maximumDistance = -1.0;
};

EdgeDistanceResult edgeDistances(const TriangleMesh& mesh, const MeshConnectivity& connectivity,
                                 const std::vector<int>& sources,
                                 const std::vector<double>& sourceDistances,
                                 const EdgeDistanceOptions& options = {});

/// The vertex path ending at `target`, read back through `previous`, from source to target.
std::vector<int> tracePath(const EdgeDistanceResult& result, int target);

} // namespace tubular
