#include "Core/Errors.h"
#include "Core/Random.h"
#include "Mesh/MeshCleaning.h"
#include "Parameterization/CylindricalMap.h"
#include "Phantoms/SmoothCurve.h"
#include "Phantoms/SweptTube.h"
#include "Phantoms/TubePhantoms.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace tubular::phantoms
{

namespace
{

// Inward displacement of a sessile polyp at footprint distance d (mm): a low dome.
double sessileProfile(const Polyp& polyp, double d)
{
  const double x = d / polyp.radius;
  return polyp.height * std::exp(-2.5 * x * x);
}

// Faces being assembled: the wall grid's, then the ones each finger adds.
struct FaceList
{
  std::vector<Eigen::Vector3i> faces;
  std::vector<int> labels;
  void add(int a, int b, int c, int label)
  {
    faces.emplace_back(a, b, c);
    labels.push_back(label);
  }
};

// Geometry of one finger-like polyp: a flared base, a stalk and a rounded head, as a profile
// (radius, height) sampled into rings of about `spacing` mm.
std::vector<Eigen::Vector2d> fingerRings(const Polyp& polyp, double stalk, double baseRadius,
                                         double spacing)
{
  const double a = stalk;

  const double b = polyp.radius; // head
  const double H = polyp.height;
  const SmoothCurve profile({{baseRadius, 0.0, 0.0},
                             {1.15 * a, 0.6 * a, 0.0},
                             {a, 1.6 * a, 0.0},
                             {a, std::max(2.0 * a, H - 2.2 * b), 0.0},
                             {0.95 * b, H - 1.5 * b, 0.0},
                             {b, H - b, 0.0},
                             {0.72 * b, H - 0.3 * b, 0.0},
                             {0.0, H, 0.0}});
  const int count = std::max(4, static_cast<int>(std::round(profile.length() / spacing)));
  std::vector<Eigen::Vector2d> rings;
  for (int k = 1; k < count; ++k) // ring 0 is the base circle on the wall; the pole ends it
  {
    const Eigen::Vector3d p = profile(static_cast<double>(k) / count);
    rings.emplace_back(p.x(), p.y());
  }
  return rings;
}

} // namespace

SmoothCurve colonCentreline(double length, double wobble, std::uint64_t seed)
{
  // Control points in RAS millimetres: cecum low on the right, up the ascending colon, across
  // the transverse colon (sagging), down the descending colon, an S-shaped sigmoid, rectum.
  std::vector<Eigen::Vector3d> control = {
      {70, 10, -80},  {80, 15, -20},  {75, 20, 40},  {55, 35, 70},  {20, 50, 45},
      {-20, 50, 40},  {-55, 35, 70},  {-78, 15, 55}, {-82, 10, 0},  {-75, 10, -60},
      {-45, 30, -90}, {-10, 20, -70}, {10, 5, -100}, {0, -20, -130}};
  if (wobble > 0.0)
  {
    Random random(seed);
    for (auto& p : control)
    {
      for (int k = 0; k < 3; ++k)
      {
        p[k] += random.uniform(-wobble, wobble);
      }
    }
  }
  const double scale = length / SmoothCurve(control).length();
  for (auto& p : control)
  {
    p *= scale;
  }
  return SmoothCurve(control);
}

ColonPhantom colonPhantom(const ColonSpec& spec)
{
  if (spec.vertexCount < 1000 || !(spec.length > 0.0) || !(spec.radius > 0.0))
  {
    throw InvalidInputError("a colon phantom needs at least 1000 vertices and a positive size");
  }
  const SmoothCurve curve = colonCentreline(spec.length);

  const double circumference = kTwoPi * spec.radius;
  const int around = std::max(
      12, static_cast<int>(std::round(std::sqrt(spec.vertexCount * circumference / spec.length))));
  const int along = std::max(8, (spec.vertexCount + around - 1) / around);
  const double spacing = circumference / around;

  ColonPhantom phantom;
  phantom.around = around;
  phantom.along = along;
  Random random(spec.seed);
  const int total = spec.sessilePolyps + spec.pedunculatedPolyps;
  // Spread the finger-like polyps among the sessile ones, the first one in the cecum.
  std::vector<Polyp::Kind> kinds(total, Polyp::Kind::Sessile);
  for (int p = 0; p < spec.pedunculatedPolyps; ++p)
  {
    const double step = (total - 1.0) / std::max(1, spec.pedunculatedPolyps - 1);
    kinds[static_cast<size_t>(std::lround(p * step))] = Polyp::Kind::Pedunculated;
  }
  for (int k = 0; k < total; ++k)
  {
    Polyp polyp;
    polyp.kind = kinds[k];
    // Spread polyps along the colon, away from the ends, with seeded jitter.
    polyp.position = 0.08 + 0.84 * (k + random.uniform(0.2, 0.8)) / total;
    polyp.angle = random.uniform(0.0, kTwoPi);
    if (polyp.kind == Polyp::Kind::Sessile)
    {
      polyp.height = spec.radius * random.uniform(0.15, 0.25);
      polyp.radius = spec.radius * random.uniform(0.22, 0.3);
    }
    else
    {
      polyp.height = spec.radius * spec.fingerHeight * random.uniform(0.93, 1.07);
      polyp.radius = spec.radius * spec.fingerHeadRadius * random.uniform(0.9, 1.1);
    }
    phantom.polyps.push_back(polyp);
  }

  const double R = spec.radius;
  const double L = spec.length;
  const auto wallRadius = [=](double theta, double s)
  {
    // Wider in the proximal colon, a fold every foldSpacing mm, deepest between the taeniae.
    const double widening = 1.0 + 0.25 * std::exp(-std::pow(s / 0.2, 2)) - 0.15 * s;
    const double taeniae = 0.5 + 0.5 * std::cos(3.0 * theta);
    const double phase = std::cos(kTwoPi * s * L / spec.foldSpacing);
    const double fold = std::pow(std::max(0.0, phase), 8.0) * (0.35 + 0.65 * taeniae);
    const double taper = std::min(1.0, std::min(s, 1.0 - s) / 0.03); // no folds at the very ends
    return R * widening * (1.0 - spec.foldDepth * fold * taper);
  };
  // Footprint distance (mm) of the wall point (theta, s) from polyp k.
  const auto footprint = [&](const Polyp& polyp, double theta, double s)
  { return std::hypot((s - polyp.position) * L, angleDifference(theta, polyp.angle) * R); };

  SweepSpec sweep;
  sweep.around = around;
  sweep.along = along;
  sweep.centre = [&curve](double s) { return curve(s); };
  sweep.radius = [&](double theta, double s)
  {
    double inward = 0.0;
    for (const Polyp& polyp : phantom.polyps)
    {
      if (polyp.kind == Polyp::Kind::Sessile)
      {
        inward = std::max(inward, sessileProfile(polyp, footprint(polyp, theta, s)));
      }
    }
    return wallRadius(theta, s) - inward;
  };
  const TriangleMesh wall = sweepTube(sweep);
  const std::vector<SweepFrame> frames = sweepFrames(sweep);
  const auto vertexAngle = [&](int v) { return sweepAngle(sweep, v % around, v / around); };
  const auto vertexPosition = [&](int v) { return static_cast<double>(v / around) / (along - 1); };

  std::vector<Eigen::Vector3d> positions(wall.vertexCount());
  for (int v = 0; v < wall.vertexCount(); ++v)
  {
    positions[v] = wall.V.row(v).transpose();
  }
  std::vector<char> keepFace(wall.faceCount(), 1);
  FaceList added;

  for (size_t p = 0; p < phantom.polyps.size(); ++p)
  {
    const Polyp& polyp = phantom.polyps[p];
    if (polyp.kind != Polyp::Kind::Pedunculated)
    {
      continue;
    }
    const int label = static_cast<int>(p) + 1;
    // Cut a round hole in the wall grid around the polyp.
    const double stalk = spec.stalkRatio * polyp.radius;
    const double baseRadius = 2.0 * stalk;
    // The polyp's footprint on the wall: a disc of 1.6 base radii (wider on coarse grids).
    const double holeRadius = std::max(1.6 * baseRadius, baseRadius + 1.2 * spacing);
    std::vector<char> inside(wall.vertexCount(), 0);
    for (int v = 0; v < wall.vertexCount(); ++v)
    {
      inside[v] = footprint(polyp, vertexAngle(v), vertexPosition(v)) < holeRadius;
    }
    std::vector<int> rim;
    for (int f = 0; f < wall.faceCount(); ++f)
    {
      const bool cut = inside[wall.F(f, 0)] || inside[wall.F(f, 1)] || inside[wall.F(f, 2)];
      if (cut)
      {
        keepFace[f] = 0;
        for (int k = 0; k < 3; ++k)
        {
          if (!inside[wall.F(f, k)])
          {
            rim.push_back(wall.F(f, k));
          }
        }
      }
    }
    std::sort(rim.begin(), rim.end());
    rim.erase(std::unique(rim.begin(), rim.end()), rim.end());
    // Order the rim counter-clockwise in the (angle, axial) plane around the polyp.
    const auto polar = [&](int v)
    {
      const double dx = angleDifference(vertexAngle(v), polyp.angle) * R;
      const double dy = (vertexPosition(v) - polyp.position) * L;
      return std::atan2(dy, dx);
    };
    std::sort(rim.begin(), rim.end(), [&](int a, int b) { return polar(a) < polar(b); });

    // The finger: rings of M vertices from the base circle on the wall to a pole at the tip.
    const int M = std::max(8, static_cast<int>(std::round(kTwoPi * 0.75 * polyp.radius / spacing)));
    const Eigen::Vector3d base = sweepPoint(sweep, frames, polyp.angle, polyp.position);
    const Eigen::Vector3d outward = sweepDirection(frames, polyp.angle, polyp.position);
    const Eigen::Vector3d axial =
        (sweepPoint(sweep, frames, polyp.angle, polyp.position + 1e-4) - base).normalized();
    const Eigen::Vector3d around3 = axial.cross(outward).normalized();
    const std::vector<Eigen::Vector2d> profile = fingerRings(polyp, stalk, baseRadius, spacing);
    const double start = random.uniform(0.0, kTwoPi / M);
    std::vector<std::vector<int>> rings;
    for (size_t k = 0; k <= profile.size(); ++k)
    {
      std::vector<int> ring;
      for (int m = 0; m < M; ++m)
      {
        const double phi = start + kTwoPi * (m + 0.5 * k) / M;
        Eigen::Vector3d x;
        if (k == 0)
        {
          x = sweepPoint(sweep, frames, polyp.angle + baseRadius * std::cos(phi) / R,
                         polyp.position + baseRadius * std::sin(phi) / L);
        }
        else
        {
          const Eigen::Vector2d& rt = profile[k - 1];
          x = base - rt.y() * outward + rt.x() * (std::cos(phi) * around3 + std::sin(phi) * axial);
        }
        ring.push_back(static_cast<int>(positions.size()));
        positions.push_back(x);
      }
      rings.push_back(ring);
    }
    const int pole = static_cast<int>(positions.size());
    positions.push_back(base - polyp.height * outward);

    // Zip the rim to the base circle: both run counter-clockwise around the polyp.
    const std::vector<int>& circle = rings.front();
    const auto unwrap = [](double angle, double from)
    {
      while (angle < from)
      {
        angle += kTwoPi;
      }
      return angle;
    };
    const double from = std::remainder(start, kTwoPi);
    size_t first = 0;
    while (first < rim.size() && polar(rim[first]) < from)
    {
      ++first;
    }
    std::rotate(rim.begin(), rim.begin() + static_cast<long>(first % rim.size()), rim.end());
    const size_t nb = rim.size();
    std::vector<double> rimAngle(nb + 1);
    for (size_t i = 0; i < nb; ++i)
    {
      rimAngle[i] = unwrap(polar(rim[i]), from);
    }
    rimAngle[nb] = rimAngle[0] + kTwoPi;
    size_t i = 0;
    int j = 0;
    while (i < nb || j < M)
    {
      const double nextRim = rimAngle[std::min(i + 1, nb)];
      const double nextCircle = from + kTwoPi * (j + 1) / M;
      if (i < nb && (j == M || nextRim <= nextCircle))
      {
        added.add(rim[i], rim[(i + 1) % nb], circle[j % M], label);
        ++i;
      }
      else
      {
        added.add(circle[j % M], rim[i % nb], circle[(j + 1) % M], label);
        ++j;
      }
    }
    // Rings: each is half a step ahead of the previous one, like the wall grid.
    for (size_t k = 0; k + 1 < rings.size(); ++k)
    {
      for (int m = 0; m < M; ++m)
      {
        const int o0 = rings[k][m], o1 = rings[k][(m + 1) % M];
        const int i0 = rings[k + 1][m], i1 = rings[k + 1][(m + 1) % M];
        added.add(o0, o1, i0, label);
        added.add(i0, o1, i1, label);
      }
    }
    for (int m = 0; m < M; ++m)
    {
      added.add(rings.back()[m], rings.back()[(m + 1) % M], pole, label);
    }
  }

  // Assemble, then drop the wall vertices left inside the holes.
  TriangleMesh mesh;
  mesh.V.resize(static_cast<Eigen::Index>(positions.size()), 3);
  for (size_t v = 0; v < positions.size(); ++v)
  {
    mesh.V.row(static_cast<Eigen::Index>(v)) = positions[v].transpose();
  }
  std::vector<int> labels;
  std::vector<Eigen::Vector3i> faces;
  for (int f = 0; f < wall.faceCount(); ++f)
  {
    if (!keepFace[f])
    {
      continue;
    }
    faces.emplace_back(wall.F.row(f).transpose());
    double s = 0.0, theta = 0.0;
    const double reference = vertexAngle(wall.F(f, 0));
    for (int k = 0; k < 3; ++k)
    {
      s += vertexPosition(wall.F(f, k)) / 3.0;
      theta += (reference + angleDifference(vertexAngle(wall.F(f, k)), reference)) / 3.0;
    }
    int label = 0;
    for (size_t p = 0; p < phantom.polyps.size(); ++p)
    {
      const Polyp& polyp = phantom.polyps[p];
      if (polyp.kind == Polyp::Kind::Sessile && footprint(polyp, theta, s) < 1.3 * polyp.radius)
      {
        label = static_cast<int>(p) + 1;
      }
    }
    labels.push_back(label);
  }
  faces.insert(faces.end(), added.faces.begin(), added.faces.end());
  labels.insert(labels.end(), added.labels.begin(), added.labels.end());
  mesh.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f)
  {
    mesh.F.row(static_cast<Eigen::Index>(f)) = faces[f].transpose();
  }
  phantom.mesh = removeUnusedVertices(mesh).mesh;
  phantom.polypLabel = std::move(labels);
  return phantom;
}

} // namespace tubular::phantoms
