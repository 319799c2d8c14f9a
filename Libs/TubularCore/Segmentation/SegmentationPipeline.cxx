#include "Segmentation/SegmentationPipeline.h"

#include "Core/Errors.h"
#include "IO/MeshConversion.h"
#include "Mesh/Decimation.h"
#include "Mesh/MeshConnectivity.h"
#include "Mesh/MeshGeometry.h"
#include "Mesh/ShortestPath.h"
#include "Mesh/SurfaceOpening.h"
#include "Segmentation/MaskFilters.h"
#include "Segmentation/SurfaceExtraction.h"
#include "Segmentation/SurfaceRepair.h"

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkIntArray.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkType.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <set>
#include <sstream>

namespace tubular
{

namespace
{

std::string point(const RasPoint& p)
{
  std::ostringstream out;
  out << std::fixed << std::setprecision(1) << "(" << p[0] << ", " << p[1] << ", " << p[2] << ")";
  return out.str();
}

std::string point(const Eigen::Vector3d& p)
{
  return point(RasPoint{p.x(), p.y(), p.z()});
}

std::string grouped(size_t n)
{
  std::string digits = std::to_string(n);
  for (int i = static_cast<int>(digits.size()) - 3; i > 0; i -= 3)
  {
    digits.insert(static_cast<size_t>(i), ",");
  }
  return digits;
}

std::string number(double value)
{
  std::ostringstream out;
  out << value;
  return out.str();
}

// Timing and progress of the steps.
class StepClock
{
public:
  StepClock(SegmentationResult& result, const ProgressCallback& progress)
      : result_(result), progress_(progress, 0.0, 1.0), start_(std::chrono::steady_clock::now())
  {
  }

  void begin(const std::string& name, double fraction)
  {
    progress_.report(fraction, name);
    start_ = std::chrono::steady_clock::now();
    name_ = name;
  }

  void end(const std::string& detail = "")
  {
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    result_.steps.push_back({name_, seconds, detail});
  }

  void finish() { progress_.report(1.0, "done"); }

private:
  SegmentationResult& result_;
  ProgressRange progress_;
  std::chrono::steady_clock::time_point start_;
  std::string name_;
};

struct ImageGrid
{
  int dims[3] = {0, 0, 0};
  vtkNew<vtkMatrix4x4> ijkToRas;
  vtkNew<vtkMatrix4x4> rasToIjk;

  std::array<double, 3> index(const RasPoint& ras) const
  {
    const double p[4] = {ras[0], ras[1], ras[2], 1.0};
    double q[4];
    rasToIjk->MultiplyPoint(p, q);
    return {q[0], q[1], q[2]};
  }
  double smallestSpacing() const
  {
    double smallest = std::numeric_limits<double>::infinity();
    for (int c = 0; c < 3; ++c)
    {
      double squared = 0.0;
      for (int r = 0; r < 3; ++r)
      {
        squared += ijkToRas->GetElement(r, c) * ijkToRas->GetElement(r, c);
      }
      smallest = std::min(smallest, std::sqrt(squared));
    }
    return smallest;
  }
  RasPoint ras(double i, double j, double k) const
  {
    const double p[4] = {i, j, k, 1.0};
    double q[4];
    ijkToRas->MultiplyPoint(p, q);
    return {q[0], q[1], q[2]};
  }
};

// Tagged fluid: the voxels of the box at or above `lower`.
template <typename T>
void selectAbove(const T* data, const int dims[3], const std::array<int, 6>& box, double lower,
                 VoxelMask& mask)
{
  for (int k = box[4]; k <= box[5]; ++k)
  {
    for (int j = box[2]; j <= box[3]; ++j)
    {
      const T* row = data + static_cast<size_t>(dims[0]) * (j + static_cast<size_t>(dims[1]) * k);
      std::uint8_t* out = &mask.voxels[mask.index(0, j - box[2], k - box[4])];
      for (int i = box[0]; i <= box[1]; ++i)
      {
        const double value = static_cast<double>(row[i]);
        out[i - box[0]] = value >= lower ? 1 : 0; // NaN compares false
      }
    }
  }
}

struct Cleansing
{
  size_t fluid = 0;
  size_t band = 0;
};

// Electronic cleansing (see SegmentationSettings::taggedFluidLower): adds to `air` the fluid
// components that come within `reach` voxels of it along an axis, and the voxels between air
// and that fluid (air within reach on one side along an axis, fluid on the other). Looking along
// an axis for both keeps the band to the level between them: a wall voxel where the level meets
// the wall has fluid below it and air beside it, not on opposite sides.
Cleansing cleanse(VoxelMask& air, const VoxelMask& above, int reach)
{
  Cleansing result;
  const std::array<int, 3>& n = air.size;
  const std::array<long long, 3> stride = {1, n[0], static_cast<long long>(n[0]) * n[1]};
  const auto within = [&](const VoxelMask& m, int i, int j, int k, int axis, int sign)
  {
    int c[3] = {i, j, k};
    for (int step = 1; step <= reach; ++step)
    {
      c[axis] += sign;
      if (c[axis] < 0 || c[axis] >= n[axis])
      {
        return false;
      }
      if (m.voxels[m.index(c[0], c[1], c[2])])
      {
        return true;
      }
    }
    return false;
  };
  // Seeds: fluid voxels with air within reach along an axis; then everything connected.
  std::vector<std::uint8_t> kept(above.voxels.size(), 0);
  std::vector<size_t> stack;
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i)
      {
        const size_t v = air.index(i, j, k);
        if (!above.voxels[v] || air.voxels[v])
        {
          continue;
        }
        bool near = false;
        for (int axis = 0; axis < 3 && !near; ++axis)
        {
          near = within(air, i, j, k, axis, 1) || within(air, i, j, k, axis, -1);
        }
        if (near)
        {
          kept[v] = 1;
          stack.push_back(v);
        }
      }
  while (!stack.empty())
  {
    const size_t v = stack.back();
    stack.pop_back();
    ++result.fluid;
    const int i = static_cast<int>(v % n[0]), j = static_cast<int>((v / n[0]) % n[1]),
              k = static_cast<int>(v / (static_cast<size_t>(n[0]) * n[1]));
    const int c[3] = {i, j, k};
    for (int axis = 0; axis < 3; ++axis)
    {
      for (const int sign : {-1, 1})
      {
        if (c[axis] + sign < 0 || c[axis] + sign >= n[axis])
        {
          continue;
        }
        const size_t w = static_cast<size_t>(static_cast<long long>(v) + sign * stride[axis]);
        if (above.voxels[w] && !kept[w] && !air.voxels[w])
        {
          kept[w] = 1;
          stack.push_back(w);
        }
      }
    }
  }
  VoxelMask fluid(air.size, air.offset);
  fluid.voxels = std::move(kept);
  // The band: voxels near the kept fluid (found from the fluid's side, so only those are
  // visited) with air on the opposite side along an axis.
  std::vector<std::uint8_t> candidate(air.voxels.size(), 0);
  std::vector<size_t> candidates;
  for (size_t v = 0; v < fluid.voxels.size(); ++v)
  {
    if (!fluid.voxels[v])
    {
      continue;
    }
    const int c[3] = {static_cast<int>(v % n[0]), static_cast<int>((v / n[0]) % n[1]),
                      static_cast<int>(v / (static_cast<size_t>(n[0]) * n[1]))};
    for (int axis = 0; axis < 3; ++axis)
    {
      for (const int sign : {-1, 1})
      {
        for (int step = 1; step <= reach; ++step)
        {
          const int at = c[axis] + sign * step;
          if (at < 0 || at >= n[axis])
          {
            break;
          }
          const size_t w =
              static_cast<size_t>(static_cast<long long>(v) + sign * step * stride[axis]);
          if (fluid.voxels[w] || air.voxels[w])
          {
            break;
          }
          if (!candidate[w])
          {
            candidate[w] = 1;
            candidates.push_back(w);
          }
        }
      }
    }
  }
  std::vector<size_t> band;
  for (const size_t v : candidates)
  {
    const int i = static_cast<int>(v % n[0]), j = static_cast<int>((v / n[0]) % n[1]),
              k = static_cast<int>(v / (static_cast<size_t>(n[0]) * n[1]));
    bool between = false;
    for (int axis = 0; axis < 3 && !between; ++axis)
    {
      between = (within(fluid, i, j, k, axis, 1) && within(air, i, j, k, axis, -1)) ||
                (within(fluid, i, j, k, axis, -1) && within(air, i, j, k, axis, 1));
    }
    if (between)
    {
      band.push_back(v);
    }
  }
  for (size_t v = 0; v < air.voxels.size(); ++v)
  {
    air.voxels[v] |= fluid.voxels[v];
  }
  for (const size_t v : band)
  {
    air.voxels[v] = 1;
  }
  result.band = band.size();
  return result;
}

// The image voxel box [low, high] (inclusive) to work on.
std::array<int, 6> workingBox(const ImageGrid& grid, const SegmentationSettings& settings)
{
  std::array<int, 6> box = {0, grid.dims[0] - 1, 0, grid.dims[1] - 1, 0, grid.dims[2] - 1};
  if (!settings.clipBox)
  {
    return box;
  }
  const auto& c = *settings.clipBox;
  if (!(c[0] <= c[1] && c[2] <= c[3] && c[4] <= c[5]))
  {
    throw InvalidInputError("the clip box needs xmin <= xmax, ymin <= ymax and zmin <= zmax");
  }
  double low[3] = {1e300, 1e300, 1e300}, high[3] = {-1e300, -1e300, -1e300};
  for (int corner = 0; corner < 8; ++corner)
  {
    const auto ijk =
        grid.index({c[corner & 1 ? 1 : 0], c[corner & 2 ? 3 : 2], c[corner & 4 ? 5 : 4]});
    for (int d = 0; d < 3; ++d)
    {
      low[d] = std::min(low[d], ijk[d]);
      high[d] = std::max(high[d], ijk[d]);
    }
  }
  for (int d = 0; d < 3; ++d)
  {
    box[2 * d] = std::max(0, static_cast<int>(std::ceil(low[d] - 1e-9)));
    box[2 * d + 1] = std::min(grid.dims[d] - 1, static_cast<int>(std::floor(high[d] + 1e-9)));
    if (box[2 * d] > box[2 * d + 1])
    {
      throw InvalidInputError("the clip box lies outside the image");
    }
  }
  return box;
}

// What the selection saw: the range of the finite values, and the voxels that are no number.
struct SelectionScan
{
  double range[2] = {std::numeric_limits<double>::infinity(),
                     -std::numeric_limits<double>::infinity()};
  size_t scanned = 0;
  size_t nonFinite = 0;                               // NaN or infinite, never selected
  std::array<int, 3> nonFiniteLow{}, nonFiniteHigh{}; // their index box
};

template <typename T>
void selectVoxels(const T* data, const int dims[3], const std::array<int, 6>& box,
                  const SegmentationSettings& settings, VoxelMask& mask, SelectionScan& scan)
{
  const bool byLabel = !settings.labels.empty();
  for (int k = box[4]; k <= box[5]; ++k)
  {
    for (int j = box[2]; j <= box[3]; ++j)
    {
      const T* row = data + static_cast<size_t>(dims[0]) * (j + static_cast<size_t>(dims[1]) * k);
      std::uint8_t* out = &mask.voxels[mask.index(0, j - box[2], k - box[4])];
      for (int i = box[0]; i <= box[1]; ++i)
      {
        const double value = static_cast<double>(row[i]);
        ++scan.scanned;
        if (!std::isfinite(value))
        {
          const std::array<int, 3> at = {i, j, k};
          for (int d = 0; d < 3; ++d)
          {
            scan.nonFiniteLow[d] = scan.nonFinite ? std::min(scan.nonFiniteLow[d], at[d]) : at[d];
            scan.nonFiniteHigh[d] = scan.nonFinite ? std::max(scan.nonFiniteHigh[d], at[d]) : at[d];
          }
          ++scan.nonFinite;
          out[i - box[0]] = 0;
          continue;
        }
        scan.range[0] = std::min(scan.range[0], value);
        scan.range[1] = std::max(scan.range[1], value);
        bool selected;
        if (byLabel)
        {
          const long long label = std::llround(value);
          selected = value == static_cast<double>(label) &&
                     std::find(settings.labels.begin(), settings.labels.end(), label) !=
                         settings.labels.end();
        }
        else
        {
          selected = value >= settings.lower && value <= settings.upper;
        }
        out[i - box[0]] = selected ? 1 : 0;
      }
    }
  }
}

template <typename T>
std::set<long long> presentLabels(const T* data, size_t count)
{
  std::set<long long> labels;
  for (size_t v = 0; v < count && labels.size() <= 40; ++v)
  {
    if (!std::isfinite(static_cast<double>(data[v])))
    {
      continue;
    }
    labels.insert(std::llround(static_cast<double>(data[v])));
  }
  return labels;
}

// The image value at a voxel, for messages.
double valueAt(vtkImageData* image, int i, int j, int k)
{
  return image->GetScalarComponentAsDouble(i, j, k, 0);
}

std::string selectionText(const SegmentationSettings& settings)
{
  if (!settings.labels.empty())
  {
    std::string text = settings.labels.size() == 1 ? "label " : "labels ";
    for (size_t l = 0; l < settings.labels.size(); ++l)
    {
      text += (l ? ", " : "") + std::to_string(settings.labels[l]);
    }
    return text;
  }
  if (std::isinf(settings.lower))
  {
    return "values <= " + number(settings.upper);
  }
  if (std::isinf(settings.upper))
  {
    return "values >= " + number(settings.lower);
  }
  return "values in [" + number(settings.lower) + ", " + number(settings.upper) + "]";
}

void validateImage(vtkImageData* image, vtkMatrix4x4* ijkToRas)
{
  if (!image || !image->GetPointData()->GetScalars())
  {
    throw InvalidInputError("the volume holds no image");
  }
  if (image->GetNumberOfScalarComponents() != 1)
  {
    throw InvalidInputError("the volume has " +
                            std::to_string(image->GetNumberOfScalarComponents()) +
                            " values per voxel; segmentation needs a scalar image");
  }
  int dims[3];
  image->GetDimensions(dims);
  const int thin = std::count_if(dims, dims + 3, [](int d) { return d < 2; });
  if (thin > 0)
  {
    throw InvalidInputError("the volume is a 2D image (" + std::to_string(dims[0]) + " x " +
                            std::to_string(dims[1]) + " x " + std::to_string(dims[2]) +
                            " voxels); segmentation needs a 3D volume with at least 2 voxels "
                            "along every axis");
  }
  if (!ijkToRas || !(std::abs(ijkToRas->Determinant()) > 0.0))
  {
    throw InvalidInputError("the volume's IJK-to-RAS matrix is singular");
  }
}

// Image voxel nearest to the seed, checked against the image and the selection.
// The image voxel nearest to the seed; refuses a seed outside the image or the working box.
std::array<int, 3> seedImageVoxel(const ImageGrid& grid, const RasPoint& seed,
                                  const std::array<int, 6>& box)
{
  const auto ijk = grid.index(seed);
  std::array<int, 3> voxel;
  for (int d = 0; d < 3; ++d)
  {
    voxel[d] = static_cast<int>(std::lround(ijk[d]));
    if (voxel[d] < 0 || voxel[d] >= grid.dims[d])
    {
      throw InvalidInputError("the seed point " + point(seed) + " RAS lies outside the image (" +
                              std::to_string(grid.dims[0]) + " x " + std::to_string(grid.dims[1]) +
                              " x " + std::to_string(grid.dims[2]) + " voxels)");
    }
    if (voxel[d] < box[2 * d] || voxel[d] > box[2 * d + 1])
    {
      throw InvalidInputError("the seed point " + point(seed) + " RAS lies outside the clip box");
    }
  }
  return voxel;
}

// The selected mask voxel at (or within two voxels of) the seed.
std::array<int, 3> seedVoxel(const ImageGrid& grid, const RasPoint& seed, const VoxelMask& mask,
                             vtkImageData* image, const SegmentationSettings& settings)
{
  const std::array<int, 6> box = {mask.offset[0], mask.offset[0] + mask.size[0] - 1,
                                  mask.offset[1], mask.offset[1] + mask.size[1] - 1,
                                  mask.offset[2], mask.offset[2] + mask.size[2] - 1};
  const std::array<int, 3> voxel = seedImageVoxel(grid, seed, box);
  std::array<int, 3> local;
  for (int d = 0; d < 3; ++d)
  {
    local[d] = voxel[d] - mask.offset[d];
  }
  // A seed placed a voxel or two off the selection (a click near a wall) still counts.
  int best = std::numeric_limits<int>::max();
  std::array<int, 3> found = local;
  for (int dz = -2; dz <= 2; ++dz)
  {
    for (int dy = -2; dy <= 2; ++dy)
    {
      for (int dx = -2; dx <= 2; ++dx)
      {
        const int x = local[0] + dx, y = local[1] + dy, z = local[2] + dz;
        const int d2 = dx * dx + dy * dy + dz * dz;
        if (mask.inside(x, y, z) && mask.at(x, y, z) && d2 < best)
        {
          best = d2;
          found = {x, y, z};
        }
      }
    }
  }
  if (best == std::numeric_limits<int>::max())
  {
    throw InvalidInputError("the seed point " + point(seed) +
                            " RAS is not in the selected voxels (" + selectionText(settings) +
                            "; the value there is " +
                            number(valueAt(image, voxel[0], voxel[1], voxel[2])) + ")");
  }
  return found;
}

// Centroids of the boundary loops, largest loop first (as TopologyReport lists their sizes).
std::vector<RasPoint> loopCentres(const TriangleMesh& mesh)
{
  auto loops = boundaryLoops(mesh, buildConnectivity(mesh));
  std::stable_sort(loops.begin(), loops.end(),
                   [](const auto& a, const auto& b) { return a.size() > b.size(); });
  std::vector<RasPoint> centres;
  for (const auto& loop : loops)
  {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const int v : loop)
    {
      c += mesh.V.row(v).transpose();
    }
    c /= static_cast<double>(loop.size());
    centres.push_back({c.x(), c.y(), c.z()});
  }
  return centres;
}

std::string handleText(const std::vector<HandleLoop>& handles)
{
  std::ostringstream out;
  for (size_t h = 0; h < handles.size(); ++h)
  {
    out << (h ? "; " : "") << "near " << point(handles[h].location) << " RAS (a loop of "
        << std::fixed << std::setprecision(1) << handles[h].length << " mm around it)";
  }
  return out.str();
}

} // namespace

// The two vertices of a connected surface farthest apart along its edges (two sweeps): the
// ends of a tube.
std::array<int, 2> farthestPair(const TriangleMesh& mesh, const MeshConnectivity& c)
{
  int a = mesh.F(0, 0);
  for (int sweep = 0; sweep < 2; ++sweep)
  {
    const EdgeDistanceResult d = edgeDistances(mesh, c, {a}, {0.0});
    int far = a;
    for (int v = 0; v < mesh.vertexCount(); ++v)
    {
      if (std::isfinite(d.distance[v]) && d.distance[v] > d.distance[far])
      {
        far = v;
      }
    }
    if (sweep == 0)
    {
      a = far;
    }
    else
    {
      return {a, far};
    }
  }
  return {a, a};
}

std::string segmentGaps(const std::vector<SegmentationResult::Segment>& segments)
{
  std::string text;
  for (size_t i = 0; i + 1 < segments.size(); ++i)
  {
    text += (i ? ", " : "") + number(std::round(segments[i].gapToNext * 10.0) / 10.0);
  }
  return text;
}

// Opens each component of a surface of several segments at its two ends (repairing its handles
// first when asked), orders them along the colon (a chain through the nearest ends, started at
// the end lowest along S as a tube's first end is) and joins them, segment after segment.
TriangleMesh openSegments(const TriangleMesh& mesh, const SegmentationSettings& settings,
                          SegmentationResult& result, std::vector<int>& segmentOfFace)
{
  const std::vector<int> component = vertexComponents(mesh);
  const int count = 1 + *std::max_element(component.begin(), component.end());
  struct Piece
  {
    TriangleMesh mesh;
    std::array<Eigen::Vector3d, 2> ends;
  };
  std::vector<Piece> pieces;
  for (int k = 0; k < count; ++k)
  {
    std::vector<char> keep(mesh.faceCount(), 0);
    for (int f = 0; f < mesh.faceCount(); ++f)
    {
      keep[f] = component[mesh.F(f, 0)] == k;
    }
    Piece piece;
    piece.mesh = extractFaces(mesh, keep).mesh;
    if (piece.mesh.faceCount() < 8)
    {
      continue;
    }
    if (settings.repairHandles && !repairableDefect(analyzeTopology(piece.mesh)).empty())
    {
      SurfaceRepairReport repair;
      piece.mesh = repairSurface(piece.mesh, {}, repair);
      result.warnings.push_back("segment: " + repair.summary());
    }
    const MeshConnectivity c = buildConnectivity(piece.mesh);
    const std::array<int, 2> ends = farthestPair(piece.mesh, c);
    OpeningOptions options;
    options.radius = settings.openingRadius;
    options.centres = std::array<Eigen::Vector3d, 2>{piece.mesh.V.row(ends[0]).transpose(),
                                                     piece.mesh.V.row(ends[1]).transpose()};
    const OpenedSurface opened = openClosedSurface(piece.mesh, options);
    piece.mesh = opened.surface.mesh;
    piece.ends = opened.centres;
    pieces.push_back(std::move(piece));
  }
  // The chain: from the end lowest along S, always on to the nearest free end.
  std::vector<int> order;
  std::vector<char> used(pieces.size(), 0);
  int current = 0, entry = 0;
  double lowest = std::numeric_limits<double>::infinity();
  for (size_t p = 0; p < pieces.size(); ++p)
  {
    for (int e = 0; e < 2; ++e)
    {
      if (pieces[p].ends[e].z() < lowest)
      {
        lowest = pieces[p].ends[e].z();
        current = static_cast<int>(p);
        entry = e;
      }
    }
  }
  std::vector<SegmentationResult::Segment> segments;
  TriangleMesh joined;
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3i> faces;
  std::vector<int> segmentOf;
  while (current >= 0)
  {
    used[current] = 1;
    Piece& piece = pieces[current];
    SegmentationResult::Segment segment;
    const Eigen::Vector3d first = piece.ends[entry], second = piece.ends[1 - entry];
    segment.ends = {RasPoint{first.x(), first.y(), first.z()},
                    RasPoint{second.x(), second.y(), second.z()}};
    segment.triangles = piece.mesh.faceCount();
    const int offset = static_cast<int>(points.size());
    for (int v = 0; v < piece.mesh.vertexCount(); ++v)
    {
      points.push_back(piece.mesh.V.row(v).transpose());
    }
    for (int f = 0; f < piece.mesh.faceCount(); ++f)
    {
      faces.emplace_back(piece.mesh.F(f, 0) + offset, piece.mesh.F(f, 1) + offset,
                         piece.mesh.F(f, 2) + offset);
      segmentOf.push_back(static_cast<int>(segments.size()) + 1);
    }
    int next = -1, nextEntry = 0;
    double nearest = std::numeric_limits<double>::infinity();
    for (size_t p = 0; p < pieces.size(); ++p)
    {
      for (int e = 0; e < 2 && !used[p]; ++e)
      {
        const double d = (pieces[p].ends[e] - second).norm();
        if (d < nearest)
        {
          nearest = d;
          next = static_cast<int>(p);
          nextEntry = e;
        }
      }
    }
    segment.gapToNext = next >= 0 ? nearest : 0.0;
    segments.push_back(segment);
    current = next;
    entry = nextEntry;
  }
  result.segments = segments;
  joined.V.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (size_t v = 0; v < points.size(); ++v)
  {
    joined.V.row(static_cast<Eigen::Index>(v)) = points[v].transpose();
  }
  joined.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f)
  {
    joined.F.row(static_cast<Eigen::Index>(f)) = faces[f].transpose();
  }
  segmentOfFace = std::move(segmentOf);
  return joined;
}

SegmentationSettings colonLumenSettings()
{
  SegmentationSettings s;
  s.upper = -800.0;
  // Tagged fluid lies at +300 to +1000 HU; 200 leaves room for noise and partial volume at its
  // edge and stays well above soft tissue (40 HU).
  s.taggedFluidLower = 200.0;
  s.component = SegmentationSettings::Component::LargestInside;
  // A segment of a collapsed colon holds tens of millilitres of air even when short (a 25 mm
  // wide lumen over 40 mm is 20 mL); gas bubbles of the small bowel and the abdomen are mostly
  // smaller. What is kept is listed in the report, segment by segment.
  s.segmentMinimumVolume = 20000.0;
  s.repair = ManifoldRepair::Carve;
  s.fillCavities = true;
  s.smoothing = 0.15;
  s.opening = SegmentationSettings::Opening::FarthestEnds;
  return s;
}

SegmentationSettings boneSettings()
{
  SegmentationSettings s;
  s.lower = 700.0;
  s.minimumComponentVoxels = 50;
  s.closingIterations = 10;
  s.component = SegmentationSettings::Component::Largest;
  s.repair = ManifoldRepair::Fill;
  s.smoothing = 0.15;
  s.opening = SegmentationSettings::Opening::PrincipalAxis;
  return s;
}

SegmentationSettings labelMapSettings(std::vector<int> labels)
{
  SegmentationSettings s;
  s.labels = std::move(labels);
  s.component = SegmentationSettings::Component::Largest;
  s.repair = ManifoldRepair::Fill;
  return s;
}

std::string SegmentationResult::report() const
{
  std::ostringstream out;
  if (!repair.empty())
  {
    out << "Surface " << repair << "\n";
  }
  for (const auto& step : steps)
  {
    out << "  " << std::left << std::setw(26) << step.name << std::right << std::fixed
        << std::setprecision(2) << std::setw(7) << step.seconds << " s";
    if (!step.detail.empty())
    {
      out << "  " << step.detail;
    }
    out << "\n";
  }
  out << topology.toString();
  for (const std::string& warning : warnings)
  {
    out << "warning: " << warning << "\n";
  }
  if (!handles.empty())
  {
    out << handles.size() << (handles.size() == 1 ? " handle: " : " handles: ")
        << handleText(handles) << "\n";
  }
  for (size_t b = 0; b < boundaryCentres.size(); ++b)
  {
    out << "boundary " << b + 1 << " (" << topology.boundaryLoopSizes[b] << " edges) around "
        << point(boundaryCentres[b]) << " RAS\n";
  }
  for (size_t i = 0; i < segments.size(); ++i)
  {
    out << "segment " << i + 1 << " of " << segments.size() << ": " << segments[i].triangles
        << " triangles, from " << point(segments[i].ends[0]) << " to " << point(segments[i].ends[1])
        << " RAS";
    if (i + 1 < segments.size())
    {
      out << ", " << std::fixed << std::setprecision(1) << segments[i].gapToNext
          << " mm to segment " << i + 2;
    }
    out << "\n";
  }
  if (opened && segments.empty())
  {
    out << "opened at " << point(openingCentres[0]) << " and " << point(openingCentres[1])
        << " RAS, radius " << std::fixed << std::setprecision(1) << openingRadius << " mm\n";
  }
  return out.str();
}

SegmentationResult segmentImage(vtkImageData* image, vtkMatrix4x4* ijkToRas,
                                const SegmentationSettings& settings,
                                const ProgressCallback& progress)
{
  using Component = SegmentationSettings::Component;
  using Opening = SegmentationSettings::Opening;
  validateImage(image, ijkToRas);
  if (settings.labels.empty() && !(settings.lower <= settings.upper))
  {
    throw InvalidInputError("the threshold range is empty (lower " + number(settings.lower) +
                            " > upper " + number(settings.upper) + ")");
  }
  if (settings.component == Component::Seed && !settings.seedPoint)
  {
    throw InvalidInputError("keeping the seeded component needs a seed point");
  }
  if (settings.opening == Opening::Points && !settings.openingPoints)
  {
    throw InvalidInputError("opening at given points needs two opening points");
  }
  if (settings.closingIterations < 0 || settings.closingIterations > 50 ||
      settings.smoothing < 0.0 || settings.smoothing > 1.0 || settings.targetTriangles < 0 ||
      settings.openingRadius < 0.0)
  {
    throw InvalidInputError("closing iterations must be in [0, 50], smoothing in [0, 1], and the "
                            "triangle target and opening radius not negative");
  }

  ImageGrid grid;
  image->GetDimensions(grid.dims);
  grid.ijkToRas->DeepCopy(ijkToRas);
  vtkMatrix4x4::Invert(ijkToRas, grid.rasToIjk);

  SegmentationResult result;
  StepClock clock(result, progress);

  // Select voxels in the working box.
  clock.begin("select voxels", 0.0);
  const std::array<int, 6> box = workingBox(grid, settings);
  if (settings.component == Component::Seed)
  {
    seedImageVoxel(grid, *settings.seedPoint, box); // refuse a misplaced seed before any work
  }
  VoxelMask mask({box[1] - box[0] + 1, box[3] - box[2] + 1, box[5] - box[4] + 1},
                 {box[0], box[2], box[4]});
  SelectionScan scan;
  switch (image->GetScalarType())
  {
    vtkTemplateMacro(selectVoxels(static_cast<const VTK_TT*>(image->GetScalarPointer()), grid.dims,
                                  box, settings, mask, scan));
  default:
    throw InvalidInputError("the volume's voxel type is not supported");
  }
  const double* range = scan.range;
  if (scan.nonFinite == scan.scanned)
  {
    throw InvalidInputError(std::string("every voxel of the ") +
                            (settings.clipBox ? "clipped " : "") +
                            "image is not a number (NaN or infinite): there is nothing to select");
  }
  if (scan.nonFinite > 0)
  {
    // Where they are, in RAS: the corners of their index box.
    RasPoint corners[2];
    for (int c = 0; c < 2; ++c)
    {
      const std::array<int, 3>& ijk = c == 0 ? scan.nonFiniteLow : scan.nonFiniteHigh;
      const double in[4] = {double(ijk[0]), double(ijk[1]), double(ijk[2]), 1.0};
      double out[4];
      grid.ijkToRas->MultiplyPoint(in, out);
      corners[c] = {out[0], out[1], out[2]};
    }
    std::ostringstream where;
    where << grouped(scan.nonFinite) << " voxel" << (scan.nonFinite == 1 ? " is" : "s are")
          << " not a number (NaN or infinite) and counted as not selected";
    if (scan.nonFinite == 1)
    {
      where << ": voxel (" << scan.nonFiniteLow[0] << ", " << scan.nonFiniteLow[1] << ", "
            << scan.nonFiniteLow[2] << ") at " << point(corners[0]) << " RAS";
    }
    else
    {
      where << ", within voxels (" << scan.nonFiniteLow[0] << ", " << scan.nonFiniteLow[1] << ", "
            << scan.nonFiniteLow[2] << ") to (" << scan.nonFiniteHigh[0] << ", "
            << scan.nonFiniteHigh[1] << ", " << scan.nonFiniteHigh[2] << "), " << point(corners[0])
            << " to " << point(corners[1]) << " RAS";
    }
    result.nonFiniteVoxels = scan.nonFinite;
    result.warnings.push_back(where.str());
  }
  result.selectedVoxels = mask.count();
  if (result.selectedVoxels == 0)
  {
    if (!settings.labels.empty())
    {
      std::set<long long> labels;
      switch (image->GetScalarType())
      {
        vtkTemplateMacro(labels =
                             presentLabels(static_cast<const VTK_TT*>(image->GetScalarPointer()),
                                           static_cast<size_t>(image->GetNumberOfPoints())));
      }
      std::string present;
      for (const long long l : labels)
      {
        present += (present.empty() ? "" : ", ") + std::to_string(l);
      }
      throw InvalidInputError("no voxel has " + selectionText(settings) +
                              " (the labels present are " + present +
                              (labels.size() > 40 ? ", ..." : "") + ")");
    }
    throw InvalidInputError("no voxel has " + selectionText(settings) + " (the " +
                            (settings.clipBox ? "clipped " : "") + "image holds values from " +
                            number(range[0]) + " to " + number(range[1]) + ")");
  }
  clock.end(grouped(result.selectedVoxels) + " voxels (" + selectionText(settings) + ")");

  if (settings.taggedFluidLower)
  {
    clock.begin("tagged fluid (cleansing)", 0.05);
    VoxelMask above(mask.size, mask.offset);
    switch (image->GetScalarType())
    {
      vtkTemplateMacro(selectAbove(static_cast<const VTK_TT*>(image->GetScalarPointer()), grid.dims,
                                   box, *settings.taggedFluidLower, above));
    }
    const Cleansing cleansed = cleanse(mask, above, std::max(1, settings.fluidBandVoxels));
    result.fluidVoxels = cleansed.fluid;
    result.fluidBandVoxels = cleansed.band;
    clock.end(grouped(cleansed.fluid) + " fluid voxels (from " +
              number(*settings.taggedFluidLower) + " HU) and " + grouped(cleansed.band) +
              " of the air-fluid band added");
  }

  if (settings.minimumComponentVoxels > 1)
  {
    clock.begin("remove small components", 0.1);
    const size_t removed = removeSmallComponents(mask, settings.minimumComponentVoxels);
    clock.end(std::to_string(removed) + " under " +
              std::to_string(settings.minimumComponentVoxels) + " voxels removed");
    if (mask.count() == 0)
    {
      throw InvalidInputError("every component of the selection (" + selectionText(settings) +
                              ") is smaller than " +
                              std::to_string(settings.minimumComponentVoxels) + " voxels");
    }
  }

  // Components that need the image border or the seed are chosen before padding.
  size_t segmentMinimumVoxels = 0;
  if (settings.component == Component::LargestInside || settings.component == Component::Seed)
  {
    clock.begin("choose component", 0.2);
    KeptComponent kept;
    size_t aroundTheBody = 0;
    if (settings.component == Component::LargestInside)
    {
      // What touches the border (the air around the body) goes first, by a scanline flood, so
      // that the components are labelled in the box of what is inside, not the whole image.
      const std::vector<std::uint8_t> border = reachedFromBorder(mask, 1);
      for (size_t v = 0; v < mask.voxels.size(); ++v)
      {
        if (border[v])
        {
          mask.voxels[v] = 0;
          ++aroundTheBody;
        }
      }
      mask = cropToContent(mask, 1);
    }
    if (settings.component == Component::Seed)
    {
      kept = keepComponentAt(mask, seedVoxel(grid, *settings.seedPoint, mask, image, settings));
    }
    else if (settings.segmentMinimumVolume > 0.0)
    {
      const double voxelVolume = std::abs(grid.ijkToRas->Determinant());
      std::vector<size_t> sizes;
      segmentMinimumVoxels =
          static_cast<size_t>(std::ceil(settings.segmentMinimumVolume / voxelVolume));
      kept = keepInsideComponents(mask, segmentMinimumVoxels, sizes);
      result.segments.resize(sizes.size());
      if (kept.voxels == 0)
      {
        throw InvalidInputError("every component of the selection (" + selectionText(settings) +
                                ") touches the image border; give a seed point inside the "
                                "structure");
      }
    }
    else
    {
      kept = keepLargestComponent(mask, true);
      if (kept.voxels == 0)
      {
        throw InvalidInputError("every component of the selection (" + selectionText(settings) +
                                ") touches the image border; give a seed point inside the "
                                "structure");
      }
    }
    result.componentCount = kept.components;
    if (result.segments.size() > 1)
    {
      clock.end(std::to_string(result.segments.size()) + " segments of at least " +
                number(settings.segmentMinimumVolume / 1000.0) + " mL kept of " +
                std::to_string(kept.components) + " components inside, the largest " +
                grouped(kept.voxels) + " voxels; " + grouped(aroundTheBody) +
                " voxels touching the border left out");
    }
    else
    {
      result.segments.clear();
      clock.end(grouped(kept.voxels) + " voxels kept of " + std::to_string(kept.components) +
                " components");
    }
  }

  clock.begin("crop and pad", 0.35);
  mask = cropToContent(mask, settings.closingIterations + 2);
  clock.end(std::to_string(mask.size[0]) + " x " + std::to_string(mask.size[1]) + " x " +
            std::to_string(mask.size[2]) + " voxels");

  if (settings.closingIterations > 0)
  {
    clock.begin("closing", 0.4);
    const size_t before = mask.count();
    closeMask(mask, settings.closingIterations);
    clock.end(std::to_string(settings.closingIterations) + " dilations and erosions, " +
              grouped(mask.count() - before) + " voxels added");
  }

  if (settings.component == Component::Largest)
  {
    clock.begin("keep largest component", 0.45);
    const KeptComponent kept = keepLargestComponent(mask, false);
    result.componentCount = kept.components;
    clock.end(grouped(kept.voxels) + " voxels kept of " + std::to_string(kept.components) +
              " components");
  }

  clock.begin("manifold repair", 0.5);
  const size_t repaired = makeManifold(mask, settings.repair);
  if (settings.repair == ManifoldRepair::Carve && repaired > 0 &&
      settings.component != Component::All)
  {
    // Separating may cut off small pieces; the segments of a collapsed colon stay.
    if (result.segments.size() > 1)
    {
      removeSmallComponents(mask, segmentMinimumVoxels);
    }
    else
    {
      keepLargestComponent(mask, false);
    }
  }
  clock.end(grouped(repaired) +
            (settings.repair == ManifoldRepair::Fill ? " voxels added" : " voxels removed") +
            " where parts met only along an edge or at a corner");

  if (settings.fillCavities)
  {
    clock.begin("fill cavities", 0.55);
    const size_t filled = fillCavities(mask);
    clock.end(grouped(filled) + " voxels");
  }
  result.voxels = mask.count();

  clock.begin("marching cubes", 0.6);
  vtkSmartPointer<vtkPolyData> surface = extractMaskSurface(mask, ijkToRas);
  clock.end(grouped(static_cast<size_t>(surface->GetNumberOfPolys())) + " triangles");

  if (settings.smoothing > 0.0)
  {
    clock.begin("smoothing", 0.7);
    surface = smoothSurface(surface, settings.smoothing);
    clock.end("strength " + number(settings.smoothing));
  }
  TriangleMesh mesh = toTriangleMesh(surface);
  if (settings.targetTriangles > 0)
  {
    clock.begin("decimation", 0.8);
    mesh = decimateMesh(mesh,
                        static_cast<int>(std::min<long long>(settings.targetTriangles, 1 << 30)));
    surface = toPolyData(mesh);
    clock.end(grouped(static_cast<size_t>(mesh.faceCount())) + " triangles");
  }

  clock.begin("topology", 0.85);
  result.topology = analyzeTopology(mesh);
  if (result.topology.isCleanManifold() && result.topology.isClosed() && result.topology.genus > 0)
  {
    result.handles = findHandleLoops(mesh);
  }
  clock.end(result.topology.isCleanManifold() ? "one manifold" : "not one manifold");

  if (settings.opening != Opening::None && result.segments.size() > 1)
  {
    clock.begin("open the segments", 0.9);
    if (settings.opening == Opening::Points)
    {
      throw InvalidInputError(
          "the colon fell into " + std::to_string(result.segments.size()) +
          " segments, and two opening points name the ends of one tube: leave the opening at "
          "the segments' ends, or raise the segments' minimum volume to keep one");
    }
    std::vector<int> segmentOfFace;
    mesh = openSegments(mesh, settings, result, segmentOfFace);
    surface = toPolyData(mesh);
    vtkNew<vtkIntArray> segmentArray;
    segmentArray->SetName("Segment");
    for (const int segment : segmentOfFace)
    {
      segmentArray->InsertNextValue(segment);
    }
    surface->GetCellData()->AddArray(segmentArray);
    result.topology = analyzeTopology(mesh);
    result.opened = true;
    result.openingCentres = result.segments.front().ends;
    clock.end(std::to_string(result.segments.size()) + " segments, gaps " +
              segmentGaps(result.segments) + " mm");
  }
  else if (settings.opening != Opening::None)
  {
    if (settings.repairHandles && !repairableDefect(result.topology).empty() &&
        result.topology.isClosed())
    {
      SurfaceRepairOptions repairOptions;
      // Finer than the segmentation's voxels, so the repair moves the surface less than they do.
      repairOptions.resolution = std::min(0.5, 0.5 * grid.smallestSpacing());
      clock.begin("handle repair", 0.87);
      SurfaceRepairReport repairReport;
      mesh = repairSurface(mesh, repairOptions, repairReport);
      result.repair = repairReport.summary();
      for (const std::string& warning : repairReport.warnings)
      {
        result.warnings.push_back(warning);
      }
      result.topology = analyzeTopology(mesh);
      clock.end(repairReport.defect + " mended at " + number(repairOptions.resolution) + " mm");
      result.handles.clear();
      if (result.topology.isCleanManifold() && result.topology.genus > 0)
      {
        result.handles = findHandleLoops(mesh);
      }
    }
    clock.begin("open ends", 0.9);
    const TopologyReport& t = result.topology;
    if (!t.isCleanManifold() || !t.isClosed() || t.genus != 0)
    {
      std::string problem = "the segmented surface cannot be opened into a tube: ";
      if (t.componentCount > 1)
      {
        problem += "it has " + std::to_string(t.componentCount) +
                   " separate parts (keep one component, or fill the cavities)";
      }
      else if (!result.handles.empty())
      {
        problem += std::string(result.repair.empty() ? "" : "even after the repair, ") + "it has " +
                   std::to_string(result.handles.size()) +
                   (result.handles.size() == 1 ? " handle, " : " handles, ") +
                   handleText(result.handles) +
                   "; change the threshold, close less, or separate parts that touch (carve); "
                   "opening \"none\" keeps the closed surface to look at";
      }
      else
      {
        const auto problems = tubeProblems(t);
        for (size_t p = 0; p < problems.size(); ++p)
        {
          problem += (p ? "; " : "") + problems[p];
        }
      }
      throw TopologyError(problem);
    }
    OpeningOptions options;
    options.radius = settings.openingRadius;
    if (settings.opening == Opening::Points)
    {
      const auto& p = *settings.openingPoints;
      options.centres = std::array<Eigen::Vector3d, 2>{Eigen::Vector3d(p[0][0], p[0][1], p[0][2]),
                                                       Eigen::Vector3d(p[1][0], p[1][1], p[1][2])};
      // An opening point farther from the surface than the surface is large belongs to another
      // object (or another scan's coordinates): refused, not snapped to the nearest wall.
      const double size = (mesh.V.colwise().maxCoeff() - mesh.V.colwise().minCoeff()).norm();
      for (int e = 0; e < 2; ++e)
      {
        const double distance =
            (mesh.V.rowwise() - (*options.centres)[e].transpose()).rowwise().norm().minCoeff();
        if (!(distance <= size))
        {
          throw InvalidInputError(
              "opening point " + std::to_string(e + 1) + " " + point((*options.centres)[e]) +
              " RAS lies " + number(std::round(distance * 10.0) / 10.0) +
              " mm from the surface, farther than the surface's size (" +
              number(std::round(size * 10.0) / 10.0) + " mm); place it at an end of the tube");
        }
      }
    }
    else if (settings.opening == Opening::FarthestEnds)
    {
      std::array<double, 9> axes;
      for (int c = 0; c < 3; ++c)
      {
        for (int r = 0; r < 3; ++r)
        {
          axes[3 * c + r] = ijkToRas->GetElement(r, c);
        }
      }
      const auto ends = tubeEndCentres(mask, axes);
      const RasPoint a = grid.ras(ends[0][0] + mask.offset[0], ends[0][1] + mask.offset[1],
                                  ends[0][2] + mask.offset[2]);
      const RasPoint b = grid.ras(ends[1][0] + mask.offset[0], ends[1][1] + mask.offset[1],
                                  ends[1][2] + mask.offset[2]);
      options.centres = std::array<Eigen::Vector3d, 2>{Eigen::Vector3d(a[0], a[1], a[2]),
                                                       Eigen::Vector3d(b[0], b[1], b[2])};
    }
    const OpenedSurface opened = openClosedSurface(mesh, options);
    mesh = opened.surface.mesh;
    surface = toPolyData(mesh);
    result.opened = true;
    result.openingRadius = opened.radius;
    for (int e = 0; e < 2; ++e)
    {
      result.openingCentres[e] = {opened.centres[e].x(), opened.centres[e].y(),
                                  opened.centres[e].z()};
    }
    result.topology = analyzeTopology(mesh);
    clock.end("radius " + number(std::round(opened.radius * 10.0) / 10.0) + " mm");
  }
  result.boundaryCentres = loopCentres(mesh);
  result.surface = surface;
  clock.finish();
  return result;
}

std::vector<ThresholdCandidate> compareThresholds(vtkImageData* image, vtkMatrix4x4* ijkToRas,
                                                  const SegmentationSettings& settings,
                                                  const std::vector<double>& lowers,
                                                  const ProgressCallback& progress)
{
  if (lowers.empty())
  {
    throw InvalidInputError("no candidate threshold given");
  }
  std::vector<ThresholdCandidate> candidates;
  const ProgressRange range(progress, 0.0, 1.0);
  for (size_t c = 0; c < lowers.size(); ++c)
  {
    ThresholdCandidate candidate;
    candidate.lower = lowers[c];
    SegmentationSettings run = settings;
    run.labels.clear();
    run.lower = lowers[c];
    try
    {
      candidate.result = segmentImage(image, ijkToRas, run,
                                      range.subrange(static_cast<double>(c) / lowers.size(),
                                                     static_cast<double>(c + 1) / lowers.size()));
      const auto problems = tubeProblems(candidate.result.topology);
      if (candidate.result.opened && !problems.empty())
      {
        candidate.problem = problems.front();
      }
    }
    catch (const Error& error)
    {
      candidate.problem = error.what();
    }
    candidates.push_back(std::move(candidate));
  }
  return candidates;
}

} // namespace tubular
