#include "Unfolding/Centreline.h"

#include "Core/Errors.h"
#include "Mesh/MeshConnectivity.h"
#include "Mesh/MeshTopology.h"
#include "Parameterization/Distortion.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace tubular
{

Eigen::Vector3d Centreline::at(double t) const
{
  if (axial.empty())
  {
    return Eigen::Vector3d::Zero();
  }
  if (t <= axial.front())
  {
    return points.row(0).transpose();
  }
  if (t >= axial.back())
  {
    return points.row(points.rows() - 1).transpose();
  }
  const auto it = std::upper_bound(axial.begin(), axial.end(), t);
  const auto j = static_cast<Eigen::Index>(it - axial.begin());
  const double w = (t - axial[j - 1]) / (axial[j] - axial[j - 1]);
  return ((1.0 - w) * points.row(j - 1) + w * points.row(j)).transpose();
}

Eigen::Vector3d Centreline::tangent(double t) const
{
  const double step = axial.size() > 1 ? (axial.back() - axial.front()) / (axial.size() - 1) : 1.0;
  const Eigen::Vector3d d = at(t + step) - at(t - step);
  return d.norm() > 0.0 ? Eigen::Vector3d(d.normalized()) : Eigen::Vector3d::UnitZ();
}

Centreline computeCentreline(const TriangleMesh& mesh, const CylindricalMap& map, int samples)
{
  const double h = map.length;
  if (samples <= 0)
  {
    samples = std::max(16, static_cast<int>(std::ceil(h / (kTwoPi / 64.0))) + 1);
  }
  if (samples < 2)
  {
    throw InvalidInputError("a centreline needs at least two samples");
  }
  Centreline line;
  line.axial.resize(samples);
  for (int j = 0; j < samples; ++j)
  {
    line.axial[j] = h * j / (samples - 1);
  }
  Vertices sums = Vertices::Zero(samples, 3);
  std::vector<double> weights(samples, 0.0);

  // Interior levels: the iso-axial segment of every face the level crosses.
  for (int f = 0; f < mesh.faceCount(); ++f)
  {
    const std::array<double, 3> angle = unwrappedFaceAngles(mesh.F, map.uv, f);
    double t[3];
    Eigen::Vector3d x[3];
    for (int k = 0; k < 3; ++k)
    {
      t[k] = map.uv(mesh.F(f, k), 1);
      x[k] = mesh.V.row(mesh.F(f, k)).transpose();
    }
    const double low = std::min({t[0], t[1], t[2]}), high = std::max({t[0], t[1], t[2]});
    const int first = std::max(1, static_cast<int>(std::ceil(low / h * (samples - 1))));
    const int last = std::min(samples - 2, static_cast<int>(std::floor(high / h * (samples - 1))));
    for (int j = first; j <= last; ++j)
    {
      const double level = line.axial[j];
      Eigen::Vector3d p[2];
      double s[2];
      int found = 0;
      // A corner exactly at the level counts as above it, so every face has 0 or 2 crossings.
      for (int k = 0; k < 3 && found < 2; ++k)
      {
        const int a = k, b = (k + 1) % 3;
        if ((t[a] < level) != (t[b] < level))
        {
          const double w = (level - t[a]) / (t[b] - t[a]);
          p[found] = (1.0 - w) * x[a] + w * x[b];
          s[found] = (1.0 - w) * angle[a] + w * angle[b];
          ++found;
        }
      }
      if (found == 2)
      {
        const double span = std::abs(s[1] - s[0]);
        sums.row(j) += (span * 0.5 * (p[0] + p[1])).transpose();
        weights[j] += span;
      }
    }
  }

  // The ends: the boundary loops themselves, each edge weighted by its angle span.
  const MeshConnectivity c = buildConnectivity(mesh);
  for (const auto& loop : boundaryLoops(mesh, c))
  {
    const bool second = map.uv(loop.front(), 1) > 0.5 * h;
    const int j = second ? samples - 1 : 0;
    for (size_t i = 0; i < loop.size(); ++i)
    {
      const int a = loop[i], b = loop[(i + 1) % loop.size()];
      const double span = std::abs(std::remainder(map.uv(b, 0) - map.uv(a, 0), kTwoPi));
      sums.row(j) += (span * 0.5 * (mesh.V.row(a) + mesh.V.row(b)));
      weights[j] += span;
    }
  }
  line.points.resize(samples, 3);
  for (int j = 0; j < samples; ++j)
  {
    if (!(weights[j] > 0.0))
    {
      throw InvalidInputError("the axial level " + std::to_string(line.axial[j]) +
                              " meets no face; the map is not valid");
    }
    line.points.row(j) = sums.row(j) / weights[j];
  }
  return line;
}

} // namespace tubular
