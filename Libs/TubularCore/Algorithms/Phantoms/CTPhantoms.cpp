#include "Phantoms/CTPhantoms.h"

#include "Core/Errors.h"
#include "Core/Random.h"
#include "Phantoms/SmoothCurve.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <thread>

namespace tubular::phantoms
{

namespace
{

// The phantom's own frame: millimetres along the grid axes, centred on the volume. A voxel's
// frame position is spacing * (ijk - centre index); RAS = centre + direction * frame.
struct GridFrame
{
  std::array<int, 3> size;
  Eigen::Vector3d spacing;
  Eigen::Vector3d centreIndex;
  Eigen::Matrix3d direction;
  Eigen::Vector3d centreRas;

  GridFrame(const std::array<int, 3>& s, const std::array<double, 3>& sp, const Eigen::Matrix3d& d)
      : size(s), spacing(sp[0], sp[1], sp[2]), direction(d)
  {
    centreIndex = 0.5 * Eigen::Vector3d(s[0] - 1, s[1] - 1, s[2] - 1);
    centreRas = Eigen::Vector3d::Zero(); // the volume is centred on the RAS origin
  }

  Eigen::Vector3d extent() const
  {
    return spacing.cwiseProduct(Eigen::Vector3d(size[0] - 1, size[1] - 1, size[2] - 1));
  }
  Eigen::Vector3d toRas(const Eigen::Vector3d& frame) const
  {
    return centreRas + direction * frame;
  }
  Eigen::Vector3d toFrame(const Eigen::Vector3d& ras) const
  {
    return direction.transpose() * (ras - centreRas);
  }
  Eigen::Matrix4d ijkToRas() const
  {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m.topLeftCorner<3, 3>() = direction * spacing.asDiagonal();
    m.topRightCorner<3, 1>() = centreRas - direction * spacing.cwiseProduct(centreIndex);
    return m;
  }
};

void validate(const std::array<int, 3>& size, const std::array<double, 3>& spacing,
              const Eigen::Matrix3d& direction)
{
  for (int d = 0; d < 3; ++d)
  {
    if (size[d] < 8 || !(spacing[d] > 0.0))
    {
      throw InvalidInputError(
          "a CT phantom needs at least 8 voxels and a positive spacing per axis");
    }
  }
  if (!(direction.transpose() * direction).isIdentity(1e-9))
  {
    throw InvalidInputError("the CT phantom's direction matrix must be orthonormal");
  }
}

// Runs fn(kBegin, kEnd) on slabs of slices in parallel.
template <typename Function>
void forSlabs(int slices, Function fn)
{
  const int threads =
      std::max(1, std::min<int>(slices, static_cast<int>(std::thread::hardware_concurrency())));
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t)
  {
    const int begin = slices * t / threads, end = slices * (t + 1) / threads;
    pool.emplace_back([=, &fn] { fn(begin, end); });
  }
  for (auto& thread : pool)
  {
    thread.join();
  }
}

// Approximately Gaussian noise of unit variance from a hash of (seed, voxel): the sum of four
// 16-bit uniforms (bounded by +-3.5), the same for any thread layout.
double voxelNoise(std::uint64_t seed, std::uint64_t voxel)
{
  std::uint64_t z = seed ^ (voxel * 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  double sum = 0.0;
  for (int part = 0; part < 4; ++part)
  {
    sum += static_cast<double>((z >> (16 * part)) & 0xFFFFu) / 65535.0;
  }
  return (sum - 2.0) * std::sqrt(3.0);
}

// Signed distance to a tube swept along a polyline with per-point radii (negative inside),
// evaluated as the minimum over segments of a cone-capped capsule.
double polylineTubeDistance(const std::vector<Eigen::Vector3d>& points,
                            const std::vector<double>& radii, const Eigen::Vector3d& q)
{
  double best = std::numeric_limits<double>::infinity();
  for (size_t s = 0; s + 1 < points.size(); ++s)
  {
    const Eigen::Vector3d ab = points[s + 1] - points[s];
    const double t = std::clamp((q - points[s]).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    const double d = (q - points[s] - t * ab).norm() - ((1.0 - t) * radii[s] + t * radii[s + 1]);
    best = std::min(best, d);
  }
  return best;
}

// Writes min(current, tube distance) into `field` (frame millimetres) for the voxels near the
// polyline: each segment visits only its own bounding box.
void rasterizeTube(const GridFrame& grid, const std::vector<Eigen::Vector3d>& points,
                   const std::vector<double>& radii, double margin, std::vector<float>& field,
                   std::vector<int>* nearest = nullptr)
{
  const int nx = grid.size[0], ny = grid.size[1], nz = grid.size[2];
  forSlabs(nz,
           [&](int kBegin, int kEnd)
           {
             for (size_t s = 0; s + 1 < points.size(); ++s)
             {
               const Eigen::Vector3d a = points[s], b = points[s + 1];
               const double reach = std::max(radii[s], radii[s + 1]) + margin;
               int lo[3], hi[3];
               for (int d = 0; d < 3; ++d)
               {
                 const double low = std::min(a[d], b[d]) - reach;
                 const double high = std::max(a[d], b[d]) + reach;
                 lo[d] = std::max(
                     0, static_cast<int>(std::floor(low / grid.spacing[d] + grid.centreIndex[d])));
                 hi[d] = std::min(
                     grid.size[d] - 1,
                     static_cast<int>(std::ceil(high / grid.spacing[d] + grid.centreIndex[d])));
               }
               lo[2] = std::max(lo[2], kBegin);
               hi[2] = std::min(hi[2], kEnd - 1);
               const Eigen::Vector3d ab = b - a;
               const double ab2 = ab.squaredNorm();
               for (int k = lo[2]; k <= hi[2]; ++k)
               {
                 for (int j = lo[1]; j <= hi[1]; ++j)
                 {
                   for (int i = lo[0]; i <= hi[0]; ++i)
                   {
                     const Eigen::Vector3d q((i - grid.centreIndex[0]) * grid.spacing[0],
                                             (j - grid.centreIndex[1]) * grid.spacing[1],
                                             (k - grid.centreIndex[2]) * grid.spacing[2]);
                     const double t = std::clamp((q - a).dot(ab) / ab2, 0.0, 1.0);
                     const double d =
                         (q - a - t * ab).norm() - ((1.0 - t) * radii[s] + t * radii[s + 1]);
                     const size_t index =
                         static_cast<size_t>(i) +
                         static_cast<size_t>(nx) * (j + static_cast<size_t>(ny) * k);
                     float& value = field[index];
                     if (static_cast<float>(d) < value)
                     {
                       value = static_cast<float>(d);
                       if (nearest)
                       {
                         (*nearest)[index] = static_cast<int>(s);
                       }
                     }
                   }
                 }
               }
             }
           });
}

// Samples `curve` about every `step` mm.
std::vector<Eigen::Vector3d> samplePolyline(const SmoothCurve& curve, double step)
{
  const int count = std::max(2, static_cast<int>(std::ceil(curve.length() / step)) + 1);
  std::vector<Eigen::Vector3d> points(count);
  for (int i = 0; i < count; ++i)
  {
    points[i] = curve(static_cast<double>(i) / (count - 1));
  }
  return points;
}

// A unit vector perpendicular to `tangent`, turned by `angle` around it.
Eigen::Vector3d perpendicular(const Eigen::Vector3d& tangent, double angle)
{
  const Eigen::Vector3d t = tangent.normalized();
  const Eigen::Vector3d helper =
      std::abs(t.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d n = (helper - helper.dot(t) * t).normalized();
  return std::cos(angle) * n + std::sin(angle) * t.cross(n);
}

} // namespace

double CTColonPhantom::tubeWallDistance(const Eigen::Vector3d& ras) const
{
  return polylineTubeDistance(centreline, std::vector<double>(centreline.size(), radius), ras);
}

namespace
{

// The dependent direction in the cross-section of a tube with tangent `t`: gravity without its
// component along the tube.
Eigen::Vector3d crossSectionDown(const Eigen::Vector3d& gravity, const Eigen::Vector3d& t)
{
  const Eigen::Vector3d tangent = t.normalized();
  const Eigen::Vector3d down = gravity - gravity.dot(tangent) * tangent;
  return down.norm() > 1e-9 ? Eigen::Vector3d(down.normalized()) : gravity;
}

} // namespace

double CTColonPhantom::heightAboveBottom(const Eigen::Vector3d& ras, bool* pooled) const
{
  size_t best = 0;
  double bestDistance = std::numeric_limits<double>::infinity();
  for (size_t s = 0; s + 1 < centreline.size(); ++s)
  {
    const Eigen::Vector3d a = centreline[s], ab = centreline[s + 1] - a;
    const double t = std::clamp((ras - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    const double d = (ras - a - t * ab).norm();
    if (d < bestDistance)
    {
      bestDistance = d;
      best = s;
    }
  }
  if (pooled)
  {
    *pooled = std::any_of(fluidPools.begin(), fluidPools.end(),
                          [&](const auto& pool) { return best >= pool[0] && best <= pool[1]; });
  }
  const Eigen::Vector3d down = crossSectionDown(gravity, centreline[best + 1] - centreline[best]);
  return radius - (ras - centreline[best]).dot(down);
}

CTColonPhantom ctColonPhantom(const CTColonSpec& spec, const ProgressCallback& progress)
{
  validate(spec.size, spec.spacing, spec.direction);
  if (!(spec.radius > 0.0) || !(spec.colonLength > 10.0 * spec.radius))
  {
    throw InvalidInputError("the CT colon phantom needs a positive radius and a colon at least "
                            "ten radii long");
  }
  const ProgressRange report(progress, 0.0, 1.0);
  const GridFrame grid(spec.size, spec.spacing, spec.direction);
  const Eigen::Vector3d extent = grid.extent();
  const double ax = 0.47 * extent.x(), ay = 0.42 * extent.y(); // body ellipse semi-axes
  const double fatLayer = std::min(15.0, 0.1 * std::min(ax, ay));

  // The centreline in the frame, centred on the body.
  std::vector<Eigen::Vector3d> line = samplePolyline(colonCentreline(spec.colonLength), 1.0);
  Eigen::Vector3d low = line.front(), high = line.front();
  for (const auto& p : line)
  {
    low = low.cwiseMin(p);
    high = high.cwiseMax(p);
  }
  const Eigen::Vector3d middle = 0.5 * (low + high);
  for (auto& p : line)
  {
    p -= middle;
  }
  // Gravity in the frame: posterior when supine, anterior when prone.
  const Eigen::Vector3d gravityRas(0.0, spec.prone ? 1.0 : -1.0, 0.0);
  const Eigen::Vector3d gravity = spec.direction.transpose() * gravityRas;
  if (spec.prone && spec.proneSag != 0.0)
  {
    // Prone, the transverse colon (the middle of its length) sags toward the anterior wall.
    for (size_t i = 0; i < line.size(); ++i)
    {
      const double u = static_cast<double>(i) / (line.size() - 1);
      const double bump = std::exp(-0.5 * std::pow((u - 0.48) / 0.1, 2));
      line[i] += spec.proneSag * bump * gravity;
    }
  }
  std::vector<double> arc(line.size(), 0.0);
  for (size_t i = 1; i < line.size(); ++i)
  {
    arc[i] = arc[i - 1] + (line[i] - line[i - 1]).norm();
  }
  const double margin = spec.radius + fatLayer + 5.0;
  for (const auto& p : line)
  {
    const double ex = (std::abs(p.x()) + margin) / ax, ey = (std::abs(p.y()) + margin) / ay;
    if (ex * ex + ey * ey > 1.0 ||
        std::abs(p.z()) + spec.radius + 3.0 * grid.spacing.z() > 0.5 * extent.z())
    {
      throw InvalidInputError("the CT phantom's colon does not fit in the volume: use a larger "
                              "volume, a shorter colon or a smaller radius");
    }
  }
  for (size_t i = 0; i < line.size(); i += 4)
  {
    for (size_t j = i; j < line.size(); j += 4)
    {
      if (arc[j] - arc[i] > M_PI * spec.radius &&
          (line[i] - line[j]).norm() < 2.0 * spec.radius + 4.0)
      {
        throw InvalidInputError("the CT phantom's colon would touch itself: use a longer colon "
                                "or a smaller radius");
      }
    }
  }

  // Radii: haustral folds narrow the lumen, away from the ends.
  std::vector<double> radii(line.size(), spec.radius);
  if (spec.folds && spec.foldSpacing > 0.0)
  {
    for (size_t i = 0; i < line.size(); ++i)
    {
      const double s = arc[i];
      if (s < spec.foldSpacing || s > arc.back() - spec.foldSpacing)
      {
        continue;
      }
      const double offset = std::remainder(s, spec.foldSpacing);
      radii[i] = spec.radius * (1.0 - spec.foldDepth * std::exp(-0.5 * offset * offset /
                                                                (spec.foldWidth * spec.foldWidth)));
    }
  }

  CTColonPhantom phantom;
  phantom.radius = spec.radius;
  phantom.gravity = gravityRas;
  phantom.fluidDepth = std::max(0.0, spec.fluidDepth);
  const auto at = [&](double u)
  { return static_cast<size_t>(std::clamp(u, 0.0, 1.0) * (line.size() - 2)); };
  if (phantom.fluidDepth > 0.0)
  {
    for (const auto& pool : spec.fluidPools)
    {
      phantom.fluidPools.push_back({at(pool[0]), at(pool[1])});
    }
  }
  for (const auto& stretch : spec.collapsed)
  {
    phantom.collapsed.push_back({at(stretch[0]), at(stretch[1])});
  }
  for (const auto& p : line)
  {
    phantom.centreline.push_back(grid.toRas(p));
  }
  Random random(spec.seed);
  std::vector<Eigen::Vector3d> polypFrame;
  for (int p = 0; p < spec.polyps; ++p)
  {
    const double position = 0.1 + 0.8 * (p + random.uniform(0.2, 0.8)) / spec.polyps;
    const size_t i = static_cast<size_t>(position * (line.size() - 1));
    const Eigen::Vector3d tangent = line[std::min(i + 1, line.size() - 1)] - line[i - 1];
    const double radius = random.uniform(3.0, 7.0);
    const Eigen::Vector3d centre =
        line[i] + (radii[i] - 0.3 * radius) * perpendicular(tangent, random.uniform(0.0, 2 * M_PI));
    polypFrame.push_back(centre);
    phantom.polypCentres.push_back(grid.toRas(centre));
    phantom.polypRadii.push_back(radius);
  }
  std::vector<Eigen::Vector3d> gasFrame;
  for (int attempt = 0; attempt < 1000 && static_cast<int>(gasFrame.size()) < spec.gasPockets;
       ++attempt)
  {
    const double radius = random.uniform(3.0, 8.0);
    const Eigen::Vector3d centre(random.uniform(-0.7, 0.7) * ax, random.uniform(-0.6, 0.6) * ay,
                                 random.uniform(-0.4, 0.4) * extent.z());
    const double clearance =
        polylineTubeDistance(line, std::vector<double>(line.size(), spec.radius), centre);
    const double ex = centre.x() / ax, ey = centre.y() / ay;
    const bool apart =
        std::all_of(gasFrame.begin(), gasFrame.end(),
                    [&](const Eigen::Vector3d& g) { return (g - centre).norm() > 25.0; });
    if (clearance > radius + 12.0 && ex * ex + ey * ey < 0.5 && apart &&
        std::abs(centre.y() + 0.7 * ay) > 30.0)
    {
      gasFrame.push_back(centre);
      phantom.gasPocketCentres.push_back(grid.toRas(centre));
      phantom.gasPocketRadii.push_back(radius);
    }
  }
  report.report(0.05, "colon centreline");

  const size_t voxels = static_cast<size_t>(spec.size[0]) * spec.size[1] * spec.size[2];
  std::vector<float> lumen(voxels, std::numeric_limits<float>::max());
  std::vector<int> segment;
  const bool segmented = phantom.fluidDepth > 0.0 || !phantom.collapsed.empty();
  if (segmented)
  {
    segment.assign(voxels, -1);
  }
  rasterizeTube(grid, line, radii, 2.0, lumen, segmented ? &segment : nullptr);
  std::vector<char> collapsedAt(line.size(), 0);
  for (const auto& stretch : phantom.collapsed)
  {
    for (size_t s = stretch[0]; s <= stretch[1] && s < line.size(); ++s)
    {
      collapsedAt[s] = 1;
    }
  }
  // Per segment: pooled or not, and its cross-section's dependent direction.
  std::vector<char> pooled(line.size(), 0);
  std::vector<Eigen::Vector3d> down(line.size(), gravity);
  for (const auto& pool : phantom.fluidPools)
  {
    for (size_t s = pool[0]; s <= pool[1] && s + 1 < line.size(); ++s)
    {
      pooled[s] = 1;
    }
  }
  for (size_t s = 0; s + 1 < line.size(); ++s)
  {
    down[s] = crossSectionDown(gravity, line[s + 1] - line[s]);
  }
  const double level = phantom.fluidDepth;
  const double blur = grid.spacing.minCoeff(); // partial volume across the air-fluid level
  report.report(0.6, "colon lumen");

  phantom.image.size = spec.size;
  phantom.image.ijkToRas = grid.ijkToRas();
  phantom.image.values.resize(voxels);
  const int nx = spec.size[0], ny = spec.size[1];
  const double spineY = -0.7 * ay, spineRadius = std::min(15.0, 0.25 * ay);
  forSlabs(spec.size[2],
           [&](int kBegin, int kEnd)
           {
             for (int k = kBegin; k < kEnd; ++k)
             {
               for (int j = 0; j < ny; ++j)
               {
                 for (int i = 0; i < nx; ++i)
                 {
                   const size_t index = static_cast<size_t>(i) +
                                        static_cast<size_t>(nx) * (j + static_cast<size_t>(ny) * k);
                   const Eigen::Vector3d q((i - grid.centreIndex[0]) * grid.spacing[0],
                                           (j - grid.centreIndex[1]) * grid.spacing[1],
                                           (k - grid.centreIndex[2]) * grid.spacing[2]);
                   const double ex = q.x() / ax, ey = q.y() / ay;
                   const double rho = std::sqrt(ex * ex + ey * ey);
                   double value = hu::kAir;
                   if (rho < 1.0)
                   {
                     value = (1.0 - rho) * std::min(ax, ay) < fatLayer ? hu::kFat : hu::kSoftTissue;
                     const double spine = std::hypot(q.x(), q.y() - spineY);
                     if (spine < spineRadius)
                     {
                       value = spine > spineRadius - 3.0 ? hu::kCorticalBone : hu::kCancellousBone;
                     }
                     bool air = false;
                     if (lumen[index] < 0.0f &&
                         !(segmented && segment[index] >= 0 && collapsedAt[segment[index]]))
                     {
                       air = true;
                       for (size_t p = 0; p < polypFrame.size() && air; ++p)
                       {
                         air = (q - polypFrame[p]).norm() >= phantom.polypRadii[p];
                       }
                     }
                     const bool lumenAir = air;
                     for (size_t g = 0; g < gasFrame.size() && !air; ++g)
                     {
                       air = (q - gasFrame[g]).norm() < phantom.gasPocketRadii[g];
                     }
                     if (air)
                     {
                       value = hu::kAir;
                       const int s = phantom.fluidDepth > 0.0 && lumenAir ? segment[index] : -1;
                       if (s >= 0 && pooled[s])
                       {
                         // Height above the cross-section's (unnarrowed) bottom.
                         const double height = spec.radius - (q - line[s]).dot(down[s]);
                         const double fluid = std::clamp((level - height) / blur + 0.5, 0.0, 1.0);
                         value = hu::kAir + (spec.fluidValue - hu::kAir) * fluid;
                       }
                     }
                   }
                   value += spec.noise * voxelNoise(spec.seed, index);
                   phantom.image.values[index] =
                       static_cast<std::int16_t>(std::lround(std::clamp(value, -1024.0, 3071.0)));
                 }
               }
             }
           });
  report.report(1.0, "CT values");
  return phantom;
}

double CTBonePhantom::surfaceDistance(const Eigen::Vector3d& ras) const
{
  return polylineTubeDistance(axis, radii, ras);
}

CTBonePhantom ctBonePhantom(const CTBoneSpec& spec)
{
  validate(spec.size, spec.spacing, spec.direction);
  if (!(spec.radius > spec.cortexThickness) || !(spec.cortexThickness > 0.0) ||
      !(spec.length > 4.0 * spec.radius))
  {
    throw InvalidInputError("the CT bone phantom needs a radius larger than its cortex and a "
                            "length of at least four radii");
  }
  const GridFrame grid(spec.size, spec.spacing, spec.direction);
  // A gentle S in the frame's x-y plane along x, like a clavicle seen from above.
  const double L = spec.length;
  std::vector<Eigen::Vector3d> control;
  for (int c = 0; c <= 6; ++c)
  {
    const double x = (c / 6.0 - 0.5) * L;
    control.emplace_back(x, 0.12 * L * std::sin(2.0 * M_PI * c / 6.0),
                         0.03 * L * std::sin(M_PI * c / 6.0));
  }
  SmoothCurve curve(control);
  const double scale = L / curve.length();
  for (auto& p : control)
  {
    p *= scale;
  }
  const std::vector<Eigen::Vector3d> line = samplePolyline(SmoothCurve(control), 1.0);
  std::vector<double> radii(line.size());
  for (size_t i = 0; i < line.size(); ++i)
  {
    const double s = static_cast<double>(i) / (line.size() - 1);
    const double swell =
        std::exp(-std::pow((s - 0.08) / 0.08, 2)) + std::exp(-std::pow((s - 0.92) / 0.08, 2));
    radii[i] = spec.radius * (1.0 + 0.6 * swell);
  }
  const Eigen::Vector3d half = 0.5 * grid.extent();
  for (size_t i = 0; i < line.size(); ++i)
  {
    if ((line[i].cwiseAbs().array() + radii[i] + 4.0 * grid.spacing.maxCoeff() > half.array())
            .any())
    {
      throw InvalidInputError("the CT bone phantom does not fit in the volume: use a larger "
                              "volume or a shorter bone");
    }
  }

  CTBonePhantom phantom;
  for (const auto& p : line)
  {
    phantom.axis.push_back(grid.toRas(p));
  }
  phantom.radii = radii;
  const size_t voxels = static_cast<size_t>(spec.size[0]) * spec.size[1] * spec.size[2];
  std::vector<float> distance(voxels, std::numeric_limits<float>::max());
  rasterizeTube(grid, line, radii, 2.0, distance);
  phantom.image.size = spec.size;
  phantom.image.ijkToRas = grid.ijkToRas();
  phantom.image.values.resize(voxels);
  for (size_t index = 0; index < voxels; ++index)
  {
    const double d = distance[index];
    double value = hu::kSoftTissue;
    if (d < 0.0)
    {
      value = d > -spec.cortexThickness ? hu::kCorticalBone : hu::kMarrow;
    }
    value += spec.noise * voxelNoise(spec.seed, index);
    phantom.image.values[index] =
        static_cast<std::int16_t>(std::lround(std::clamp(value, -1024.0, 3071.0)));
  }
  return phantom;
}

ClaviclePhantom claviclePhantom(const ClavicleSpec& spec)
{
  if (!(spec.spacing >= 0.1 && spec.spacing <= 5.0) || (spec.side != 'L' && spec.side != 'R'))
  {
    throw InvalidInputError("a clavicle phantom needs a voxel size between 0.1 and 5 mm and a side "
                            "L or R");
  }
  const double L = 140.0 + 8.0 * spec.modes[0];
  const double bend = 0.12 * (1.0 + 0.25 * spec.modes[1]);
  const double shaft = 7.0 + 0.6 * spec.modes[2];
  if (!(L > 80.0 && shaft > 3.0 && bend > 0.0))
  {
    throw InvalidInputError("clavicle phantom modes out of range");
  }
  // The right bone along x (medial end at -x), S-bent in the x-y plane (y anterior), slightly
  // arched upwards; rolled about x, then turned about z.
  std::vector<Eigen::Vector3d> control;
  for (int c = 0; c <= 6; ++c)
  {
    const double x = (c / 6.0 - 0.5) * L;
    control.emplace_back(x, bend * L * std::sin(2.0 * M_PI * c / 6.0),
                         0.03 * L * std::sin(M_PI * c / 6.0));
  }
  const double scale = L / SmoothCurve(control).length();
  const double roll = spec.roll * M_PI / 180.0, yaw = spec.yaw * M_PI / 180.0;
  const Eigen::Matrix3d rotation = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                                    Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                                       .toRotationMatrix();
  for (auto& p : control)
  {
    p = rotation * (p * scale);
    if (spec.side == 'L')
    {
      p.x() = -p.x();
    }
  }
  std::vector<Eigen::Vector3d> line = samplePolyline(SmoothCurve(control), 0.5 * spec.spacing);
  std::vector<double> radii(line.size());
  for (size_t i = 0; i < line.size(); ++i)
  {
    const double s = static_cast<double>(i) / (line.size() - 1);
    // The sternal end swells more than the acromial one.
    const double swell = 0.7 * std::exp(-std::pow((s - 0.07) / 0.08, 2)) +
                         0.45 * std::exp(-std::pow((s - 0.93) / 0.09, 2));
    radii[i] = shaft * (1.0 + swell);
  }
  // A grid that holds the bone with a margin, centred on it.
  Eigen::Vector3d low = line.front(), high = line.front();
  double reach = 0.0;
  for (size_t i = 0; i < line.size(); ++i)
  {
    low = low.cwiseMin(line[i]);
    high = high.cwiseMax(line[i]);
    reach = std::max(reach, radii[i]);
  }
  const Eigen::Vector3d middle = 0.5 * (low + high);
  std::array<int, 3> size{};
  for (int d = 0; d < 3; ++d)
  {
    size[d] = static_cast<int>(
                  std::ceil((high[d] - low[d] + 2.0 * reach + 8.0 * spec.spacing) / spec.spacing)) +
              1;
  }
  for (auto& p : line)
  {
    p -= middle;
  }
  GridFrame grid(size, {spec.spacing, spec.spacing, spec.spacing}, Eigen::Matrix3d::Identity());
  grid.centreRas = spec.position;
  const size_t voxels = static_cast<size_t>(size[0]) * size[1] * size[2];
  std::vector<float> distance(voxels, std::numeric_limits<float>::max());
  rasterizeTube(grid, line, radii, 2.0 * spec.spacing, distance);
  ClaviclePhantom phantom;
  phantom.image.size = size;
  phantom.image.ijkToRas = grid.ijkToRas();
  phantom.image.values.resize(voxels);
  for (size_t index = 0; index < voxels; ++index)
  {
    phantom.image.values[index] = distance[index] < 0.0f ? 1 : 0;
  }
  for (const auto& p : line)
  {
    phantom.axis.push_back(grid.toRas(p));
  }
  phantom.radii = radii;
  return phantom;
}

std::vector<ClavicleSubject> claviclePopulation(int count, double spacing, std::uint64_t seed)
{
  if (count < 1 || count > 999)
  {
    throw InvalidInputError("a clavicle population needs 1 to 999 subjects");
  }
  Random random(seed);
  // Standard normal deviates on the project's own generator (reproducible).
  const auto normal = [&random]() { return random.gaussian(); };
  std::vector<ClavicleSubject> subjects(count);
  std::array<double, 3> individual{};
  for (int i = 0; i < count; ++i)
  {
    ClavicleSubject& s = subjects[i];
    char id[32];
    std::snprintf(id, sizeof id, "clavicle-%02d", i + 1);
    s.id = id;
    s.pair = i / 2 + 1;
    s.group = (i / 2) % 2 == 0 ? "female" : "male";
    if (i % 2 == 0)
    {
      for (double& m : individual)
      {
        m = normal();
      }
      individual[0] += s.group == "male" ? 0.75 : -0.75;
    }
    for (int m = 0; m < 3; ++m)
    {
      s.spec.modes[m] = std::clamp(individual[m] + 0.2 * normal(), -2.5, 2.5);
    }
    s.spec.side = i % 2 == 0 ? 'R' : 'L';
    s.spec.spacing = spacing;
    s.spec.position =
        Eigen::Vector3d(random.uniform(-20, 20), random.uniform(-20, 20), random.uniform(-20, 20));
    s.spec.roll = random.uniform(-10.0, 10.0);
    s.spec.yaw = random.uniform(-10.0, 10.0);
  }
  return subjects;
}

} // namespace tubular::phantoms
