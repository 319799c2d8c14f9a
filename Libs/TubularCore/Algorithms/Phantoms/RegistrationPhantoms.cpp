#include "Phantoms/RegistrationPhantoms.h"

#include "Core/Errors.h"
#include "Core/Random.h"
#include "Parameterization/CylindricalMap.h"
#include "Phantoms/SmoothCurve.h"
#include "Phantoms/SweptTube.h"

#include <algorithm>
#include <cmath>
#include <memory>

namespace tubular::phantoms
{

namespace
{

// Everything a placed scan needs after placeColonScan returns (its point function keeps it).
struct Placed
{
  ColonMaterial material;
  ColonScanPlacement placement;
  double stretchPhase = 0.0, twistPhase = 0.0, distensionPhase = 0.0;
  std::vector<double> table; // g(sigma) at sigma = from + (to - from) k / (n - 1)
  std::unique_ptr<SmoothCurve> curve;
  SweepSpec sweep;
  std::vector<SweepFrame> frames;

  // Material arc length: g'(sigma) = 1 + stretch cos(2 pi 3 sigma + phase).
  double g(double sigma) const
  {
    const double k = kTwoPi * 3.0;
    return sigma + placement.stretch / k * std::sin(k * sigma + stretchPhase);
  }
  double twist(double sigma) const
  {
    return placement.twist * std::sin(kTwoPi * 0.8 * sigma + twistPhase);
  }
  double distension(double sigma) const
  {
    return 1.0 + placement.distension * std::cos(kTwoPi * 1.5 * sigma + distensionPhase);
  }
  double sign() const { return placement.reversed ? -1.0 : 1.0; }
  // Ring parameter t of the sweep (0 at its first ring) for material sigma, and back.
  double ringOf(double sigma) const
  {
    const double t = (g(std::clamp(sigma, placement.from, placement.to)) - table.front()) /
                     (table.back() - table.front());
    return placement.reversed ? 1.0 - t : t;
  }
  double materialOf(double t) const
  {
    const double forward = placement.reversed ? 1.0 - t : t;
    const double target =
        table.front() + std::clamp(forward, 0.0, 1.0) * (table.back() - table.front());
    const auto it = std::lower_bound(table.begin(), table.end(), target);
    const size_t i = std::clamp<size_t>(it - table.begin(), 1, table.size() - 1);
    const double a = table[i - 1], b = table[i];
    const double w = b > a ? (target - a) / (b - a) : 0.0;
    const double step = (placement.to - placement.from) / (table.size() - 1);
    return placement.from + step * (i - 1 + w);
  }
  // The scan's angle of material angle phi at material sigma.
  double angleOf(double phi, double sigma) const
  {
    return sign() * (phi + twist(sigma)) + placement.roll;
  }
  double materialAngle(double theta, double sigma) const
  {
    return sign() * (theta - placement.roll) - twist(sigma);
  }
  Eigen::Vector3d turned(Eigen::Vector3d p) const
  {
    if (placement.turnedOver)
    {
      p.x() = -p.x();
      p.y() = -p.y();
    }
    return p;
  }
};

} // namespace

ColonScan placeColonScan(const ColonMaterial& material, const ColonScanPlacement& placement)
{
  if (!(placement.from >= 0.0 && placement.to <= 1.0 && placement.to - placement.from > 0.2) ||
      !(placement.stretch >= 0.0 && placement.stretch < 0.5) ||
      !(placement.distension >= 0.0 && placement.distension < 0.5) || placement.vertexCount < 1000)
  {
    throw InvalidInputError("a colon scan holds more than a fifth of the colon, stretches and "
                            "distends by less than half and has at least 1000 vertices");
  }
  auto placed = std::make_shared<Placed>();
  Placed& p = *placed;
  p.material = material;
  p.placement = placement;
  Random random(placement.seed * 7919 + 13);
  p.stretchPhase = random.uniform(0.0, kTwoPi);
  p.twistPhase = random.uniform(0.0, kTwoPi);
  p.distensionPhase = random.uniform(0.0, kTwoPi);
  const int n = 4097;
  for (int k = 0; k < n; ++k)
  {
    p.table.push_back(p.g(placement.from + (placement.to - placement.from) * k / (n - 1.0)));
  }
  const double L = material.spec.length, R = material.spec.radius;
  const double length = L * (p.table.back() - p.table.front()) * (1.0 + placement.lengthChange);
  // The scan's centreline: the material's part from..to of a colon curve of the whole length.
  const double whole = length / (placement.to - placement.from);
  p.curve = std::make_unique<SmoothCurve>(colonCentreline(whole, placement.wobble, placement.seed));
  const double circumference = kTwoPi * R;
  p.sweep.around = std::max(
      12, static_cast<int>(std::round(std::sqrt(placement.vertexCount * circumference / length))));
  p.sweep.along = std::max(8, (placement.vertexCount + p.sweep.around - 1) / p.sweep.around);
  p.sweep.staggered = placement.staggered;
  Placed* self = placed.get();
  p.sweep.centre = [self](double t)
  {
    const double forward = self->placement.reversed ? 1.0 - t : t;
    const double on = self->placement.from + forward * (self->placement.to - self->placement.from);
    return (*self->curve)(on);
  };
  p.sweep.radius = [self, L, R](double theta, double t)
  {
    const double sigma = self->materialOf(t);
    const double phi = self->materialAngle(theta, sigma);
    const double radius = R * self->distension(sigma);
    return radius -
           self->material.inward(phi, sigma,
                                 [&](size_t k)
                                 {
                                   const SessilePolyp& polyp = self->material.polyps[k];
                                   return std::hypot((sigma - polyp.position) * L,
                                                     angleDifference(phi, polyp.angle) * radius);
                                 });
  };
  p.frames = sweepFrames(p.sweep);
  ColonScan scan;
  scan.mesh = sweepTube(p.sweep);
  if (placement.turnedOver)
  {
    scan.mesh.V.col(0) *= -1.0;
    scan.mesh.V.col(1) *= -1.0;
  }
  scan.point = [placed](double theta, double s)
  {
    const double sigma = std::clamp(s, placed->placement.from, placed->placement.to);
    return placed->turned(sweepPoint(placed->sweep, placed->frames, placed->angleOf(theta, sigma),
                                     placed->ringOf(sigma)));
  };
  scan.holds = [placed](double s)
  {
    if (!(s >= placed->placement.from && s <= placed->placement.to))
    {
      return false;
    }
    for (const auto& [a, b] : placed->placement.collapsed)
    {
      if (s >= a && s <= b)
      {
        return false;
      }
    }
    return true;
  };
  if (!placement.collapsed.empty())
  {
    // A face is collapsed where a corner's ring lies in a collapsed stretch; the rest falls into
    // runs of rings, each a segment.
    const int around = p.sweep.around, rings = p.sweep.along;
    std::vector<bool> open(rings, true);
    for (int j = 0; j < rings; ++j)
    {
      const double sigma = p.materialOf(static_cast<double>(j) / (rings - 1));
      for (const auto& [a, b] : placement.collapsed)
      {
        open[j] = open[j] && !(sigma >= a && sigma <= b);
      }
    }
    std::vector<int> ringSegment(rings, 0);
    int segment = 0;
    for (int j = 0; j + 1 < rings; ++j)
    {
      if (open[j] && open[j + 1])
      {
        segment += (j == 0 || ringSegment[j - 1] == 0) ? 1 : 0;
        ringSegment[j] = segment;
      }
    }
    scan.faceSegment.assign(scan.mesh.faceCount(), 0);
    std::vector<std::vector<int>> faces(segment);
    for (int f = 0; f < scan.mesh.faceCount(); ++f)
    {
      int low = rings;
      for (int k = 0; k < 3; ++k)
      {
        low = std::min(low, scan.mesh.F(f, k) / around);
      }
      const int s = ringSegment[low];
      scan.faceSegment[f] = s;
      if (s > 0)
      {
        faces[s - 1].push_back(f);
      }
    }
    for (int s = 0; s < segment; ++s)
    {
      std::vector<int> index(scan.mesh.vertexCount(), -1);
      TriangleMesh piece;
      std::vector<int> vertices;
      piece.F.resize(static_cast<Eigen::Index>(faces[s].size()), 3);
      for (size_t k = 0; k < faces[s].size(); ++k)
      {
        for (int c = 0; c < 3; ++c)
        {
          const int v = scan.mesh.F(faces[s][k], c);
          if (index[v] < 0)
          {
            index[v] = static_cast<int>(vertices.size());
            vertices.push_back(v);
          }
          piece.F(static_cast<Eigen::Index>(k), c) = index[v];
        }
      }
      piece.V.resize(static_cast<Eigen::Index>(vertices.size()), 3);
      for (size_t k = 0; k < vertices.size(); ++k)
      {
        piece.V.row(static_cast<Eigen::Index>(k)) = scan.mesh.V.row(vertices[k]);
      }
      scan.segments.push_back(std::move(piece));
    }
  }
  for (const SessilePolyp& polyp : material.polyps)
  {
    scan.polypTops.push_back(scan.point(polyp.angle, polyp.position));
  }
  return scan;
}

std::pair<ColonScanPlacement, ColonScanPlacement>
supineAndPronePlacements(int supineVertices, int proneVertices, bool wholeCase)
{
  ColonScanPlacement supine;
  supine.vertexCount = supineVertices;
  supine.wobble = 12.0;
  supine.seed = 3;
  ColonScanPlacement prone = supine;
  prone.vertexCount = proneVertices;
  prone.staggered = false;
  prone.turnedOver = true;
  prone.lengthChange = 0.08;
  prone.from = 0.02;
  prone.to = 0.985;
  prone.seed = 11;
  if (wholeCase)
  {
    prone.stretch = 0.15;
    prone.twist = 0.61;
    prone.distension = 0.15;
    prone.roll = 2.1;
    prone.reversed = true;
  }
  return {supine, prone};
}

} // namespace tubular::phantoms
