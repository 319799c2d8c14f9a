#include "Segmentation/VoxelMask.h"

#include "Core/Errors.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>

namespace tubular
{

namespace
{

// The corners of a 2 x 2 x 2 cube are numbered x + 2y + 4z; each face lists its corners in
// cyclic order, so that corners 0 and 2 (and 1 and 3) of a face are diagonal.
constexpr int kFaces[6][4] = {{0, 1, 3, 2}, {4, 5, 7, 6}, {0, 1, 5, 4},
                              {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 3, 7, 5}};

// For each pattern of set corners, the corner to set so that an ambiguous configuration goes
// away, or -1 when the cube is unambiguous.
struct RepairTable
{
  std::array<int, 256> corner{};

  RepairTable()
  {
    for (int pattern = 0; pattern < 256; ++pattern)
    {
      const auto set = [pattern](int c) { return (pattern >> c) & 1; };
      int choice = -1;
      for (const auto& face : kFaces)
      {
        if (set(face[0]) == set(face[2]) && set(face[1]) == set(face[3]) &&
            set(face[0]) != set(face[1]))
        {
          choice = set(face[0]) ? std::min(face[1], face[3]) : std::min(face[0], face[2]);
          break;
        }
      }
      if (choice < 0)
      {
        const int count = __builtin_popcount(static_cast<unsigned>(pattern));
        for (int c = 0; c < 4 && choice < 0; ++c)
        {
          if (count == 2 && set(c) && set(7 - c))
          {
            choice = c == 0 ? 1 : 0; // any unset corner; the next fixes finish the path
          }
          else if (count == 6 && !set(c) && !set(7 - c))
          {
            choice = c;
          }
        }
      }
      corner[pattern] = choice;
    }
  }
};

const RepairTable& repairTable()
{
  static const RepairTable table;
  return table;
}

int cubePattern(const VoxelMask& mask, int i, int j, int k)
{
  const size_t sx = mask.size[0], sxy = static_cast<size_t>(mask.size[0]) * mask.size[1];
  const size_t base = mask.index(i, j, k);
  const std::uint8_t* v = mask.voxels.data();
  return v[base] | v[base + 1] << 1 | v[base + sx] << 2 | v[base + sx + 1] << 3 |
         v[base + sxy] << 4 | v[base + sxy + 1] << 5 | v[base + sxy + sx] << 6 |
         v[base + sxy + sx + 1] << 7;
}

// Sets voxels until no cube is ambiguous; returns how many were set.
size_t fillAmbiguities(VoxelMask& mask)
{
  const RepairTable& table = repairTable();
  const int cx = mask.size[0] - 1, cy = mask.size[1] - 1, cz = mask.size[2] - 1;
  if (cx < 1 || cy < 1 || cz < 1)
  {
    return 0;
  }
  size_t changed = 0;
  std::vector<std::array<int, 3>> pending;
  const auto repair = [&](int i, int j, int k)
  {
    pending.push_back({i, j, k});
    while (!pending.empty())
    {
      const auto [a, b, c] = pending.back();
      pending.pop_back();
      const int corner = table.corner[cubePattern(mask, a, b, c)];
      if (corner < 0)
      {
        continue;
      }
      const int vi = a + (corner & 1), vj = b + ((corner >> 1) & 1), vk = c + ((corner >> 2) & 1);
      mask.voxels[mask.index(vi, vj, vk)] = 1;
      ++changed;
      // Every cube holding the changed voxel may have become ambiguous (this one included).
      for (int dz = -1; dz <= 0; ++dz)
      {
        for (int dy = -1; dy <= 0; ++dy)
        {
          for (int dx = -1; dx <= 0; ++dx)
          {
            const int x = vi + dx, y = vj + dy, z = vk + dz;
            if (x >= 0 && y >= 0 && z >= 0 && x < cx && y < cy && z < cz)
            {
              pending.push_back({x, y, z});
            }
          }
        }
      }
    }
  };
  for (int k = 0; k < cz; ++k)
  {
    for (int j = 0; j < cy; ++j)
    {
      for (int i = 0; i < cx; ++i)
      {
        if (table.corner[cubePattern(mask, i, j, k)] >= 0)
        {
          repair(i, j, k);
        }
      }
    }
  }
  return changed;
}

} // namespace

size_t VoxelMask::count() const
{
  return static_cast<size_t>(std::count(voxels.begin(), voxels.end(), std::uint8_t{1}));
}

std::vector<std::uint8_t> reachedFromBorder(const VoxelMask& mask, std::uint8_t value)
{
  const int sx = mask.size[0], sy = mask.size[1], sz = mask.size[2];
  std::vector<std::uint8_t> reached(mask.voxels.size(), 0);
  if (mask.voxels.empty())
  {
    return reached;
  }
  struct Run
  {
    int j, k, a, b; // voxels a..b of row (j, k)
  };
  std::vector<Run> stack;
  const auto open = [&](int j, int k, int i)
  { return mask.voxels[mask.index(i, j, k)] == value && !reached[mask.index(i, j, k)]; };
  // Marks the maximal run through voxel i of row (j, k) and queues it.
  const auto seed = [&](int j, int k, int i)
  {
    if (!open(j, k, i))
    {
      return;
    }
    int a = i, b = i;
    while (a > 0 && open(j, k, a - 1))
    {
      --a;
    }
    while (b + 1 < sx && open(j, k, b + 1))
    {
      ++b;
    }
    std::fill(reached.begin() + static_cast<std::ptrdiff_t>(mask.index(a, j, k)),
              reached.begin() + static_cast<std::ptrdiff_t>(mask.index(b, j, k)) + 1, 1);
    stack.push_back({j, k, a, b});
  };
  for (int k = 0; k < sz; ++k)
  {
    for (int j = 0; j < sy; ++j)
    {
      if (k == 0 || j == 0 || k == sz - 1 || j == sy - 1)
      {
        for (int i = 0; i < sx; ++i)
        {
          seed(j, k, i);
        }
      }
      else
      {
        seed(j, k, 0);
        seed(j, k, sx - 1);
      }
    }
  }
  while (!stack.empty())
  {
    const Run run = stack.back();
    stack.pop_back();
    const int rows[4][2] = {
        {run.j - 1, run.k}, {run.j + 1, run.k}, {run.j, run.k - 1}, {run.j, run.k + 1}};
    for (const auto& row : rows)
    {
      if (row[0] < 0 || row[0] >= sy || row[1] < 0 || row[1] >= sz)
      {
        continue;
      }
      for (int i = run.a; i <= run.b; ++i)
      {
        seed(row[0], row[1], i);
      }
    }
  }
  return reached;
}

VoxelMask cropToContent(const VoxelMask& mask, int margin)
{
  std::array<int, 3> low = {std::numeric_limits<int>::max(), std::numeric_limits<int>::max(),
                            std::numeric_limits<int>::max()};
  std::array<int, 3> high = {-1, -1, -1};
  for (int k = 0; k < mask.size[2]; ++k)
  {
    for (int j = 0; j < mask.size[1]; ++j)
    {
      const std::uint8_t* row = &mask.voxels[mask.index(0, j, k)];
      const auto first = std::find(row, row + mask.size[0], std::uint8_t{1});
      if (first == row + mask.size[0])
      {
        continue;
      }
      const int last = static_cast<int>(mask.size[0] - 1 -
                                        (std::find(std::reverse_iterator(row + mask.size[0]),
                                                   std::reverse_iterator(row), std::uint8_t{1}) -
                                         std::reverse_iterator(row + mask.size[0])));
      low = {std::min(low[0], static_cast<int>(first - row)), std::min(low[1], j),
             std::min(low[2], k)};
      high = {std::max(high[0], last), std::max(high[1], j), std::max(high[2], k)};
    }
  }
  if (high[0] < 0)
  {
    return VoxelMask({0, 0, 0}, mask.offset);
  }
  std::array<int, 3> size, offset;
  for (int d = 0; d < 3; ++d)
  {
    size[d] = high[d] - low[d] + 1 + 2 * margin;
    offset[d] = mask.offset[d] + low[d] - margin;
  }
  VoxelMask result(size, offset);
  for (int k = low[2]; k <= high[2]; ++k)
  {
    for (int j = low[1]; j <= high[1]; ++j)
    {
      std::copy_n(&mask.voxels[mask.index(low[0], j, k)], high[0] - low[0] + 1,
                  &result.voxels[result.index(margin, j - low[1] + margin, k - low[2] + margin)]);
    }
  }
  return result;
}

size_t makeManifold(VoxelMask& mask, ManifoldRepair repair)
{
  if (repair == ManifoldRepair::Fill)
  {
    return fillAmbiguities(mask);
  }
  // Carving the mask is filling its complement.
  for (auto& v : mask.voxels)
  {
    v ^= 1;
  }
  const size_t changed = fillAmbiguities(mask);
  for (auto& v : mask.voxels)
  {
    v ^= 1;
  }
  return changed;
}

size_t countAmbiguousConfigurations(const VoxelMask& mask)
{
  const RepairTable& table = repairTable();
  size_t count = 0;
  for (int k = 0; k + 1 < mask.size[2]; ++k)
  {
    for (int j = 0; j + 1 < mask.size[1]; ++j)
    {
      for (int i = 0; i + 1 < mask.size[0]; ++i)
      {
        count += table.corner[cubePattern(mask, i, j, k)] >= 0;
      }
    }
  }
  return count;
}

namespace
{

// Breadth-first distances (6-connected steps) from `from` over the set voxels.
struct Distances
{
  std::vector<std::uint32_t> steps;
  size_t farthest = 0;
  static constexpr std::uint32_t kUnreached = std::numeric_limits<std::uint32_t>::max();
};

Distances breadthFirst(const VoxelMask& mask, size_t from)
{
  const size_t sx = mask.size[0], sxy = sx * mask.size[1];
  Distances result;
  result.steps.assign(mask.voxels.size(), Distances::kUnreached);
  std::vector<size_t> queue = {from};
  result.steps[from] = 0;
  for (size_t head = 0; head < queue.size(); ++head)
  {
    const size_t v = queue[head];
    const int i = static_cast<int>(v % sx), j = static_cast<int>((v / sx) % mask.size[1]),
              k = static_cast<int>(v / sxy);
    const std::array<std::pair<bool, size_t>, 6> neighbours = {
        std::pair{i > 0, v - 1}, {i + 1 < mask.size[0], v + 1},
        {j > 0, v - sx},         {j + 1 < mask.size[1], v + sx},
        {k > 0, v - sxy},        {k + 1 < mask.size[2], v + sxy}};
    for (const auto& [valid, n] : neighbours)
    {
      if (valid && mask.voxels[n] && result.steps[n] == Distances::kUnreached)
      {
        result.steps[n] = result.steps[v] + 1;
        queue.push_back(n);
      }
    }
  }
  result.farthest = queue.back(); // breadth-first order ends at a farthest voxel
  return result;
}

size_t firstSetVoxel(const VoxelMask& mask)
{
  const auto start = std::find(mask.voxels.begin(), mask.voxels.end(), std::uint8_t{1});
  if (start == mask.voxels.end())
  {
    throw InvalidInputError("the mask is empty");
  }
  return static_cast<size_t>(start - mask.voxels.begin());
}

std::array<int, 3> coordinatesOf(const VoxelMask& mask, size_t index)
{
  const size_t sx = mask.size[0], sxy = sx * mask.size[1];
  return {static_cast<int>(index % sx), static_cast<int>((index / sx) % mask.size[1]),
          static_cast<int>(index / sxy)};
}

} // namespace

std::array<std::array<int, 3>, 2> farthestVoxelPair(const VoxelMask& mask)
{
  const size_t a = breadthFirst(mask, firstSetVoxel(mask)).farthest;
  const size_t b = breadthFirst(mask, a).farthest;
  return {coordinatesOf(mask, a), coordinatesOf(mask, b)};
}

std::array<std::array<double, 3>, 2> tubeEndCentres(const VoxelMask& mask,
                                                    const std::array<double, 9>& axes)
{
  const size_t a = breadthFirst(mask, firstSetVoxel(mask)).farthest;
  const Distances fromA = breadthFirst(mask, a);
  const size_t b = fromA.farthest;
  const Distances fromB = breadthFirst(mask, b);
  const Eigen::Map<const Eigen::Matrix3d> toMillimetres(axes.data());
  const auto position = [&](const std::array<int, 3>& c)
  { return Eigen::Vector3d(toMillimetres * Eigen::Vector3d(c[0], c[1], c[2])); };
  // The tube's radius if it were a straight cylinder of that volume and length.
  size_t volume = 0;
  for (const auto s : fromA.steps)
  {
    volume += s != Distances::kUnreached;
  }
  const double voxelVolume = std::abs(toMillimetres.determinant());
  const double stepLength = std::cbrt(voxelVolume);
  const double minimumStep = std::min(
      {toMillimetres.col(0).norm(), toMillimetres.col(1).norm(), toMillimetres.col(2).norm()});
  const double length = std::max(1.0, fromA.steps[b] * stepLength);
  const double radius = std::sqrt(volume * voxelVolume / (M_PI * length));

  std::array<std::array<double, 3>, 2> centres{};
  for (int e = 0; e < 2; ++e)
  {
    // The voxels near the tip (within reach along the mask, so that another part of the tube
    // passing close by does not count), their principal direction (the tube's direction there),
    // and the middle of the voxels furthest along it: the centre of the end cap.
    const std::array<int, 3> tip = coordinatesOf(mask, e == 0 ? a : b);
    const Distances& fromTip = e == 0 ? fromA : fromB;
    const Eigen::Vector3d tipPosition = position(tip);
    const double reach = std::max(4.0 * radius, 3.0 * stepLength);
    int low[3], high[3];
    for (int d = 0; d < 3; ++d)
    {
      const double extent = reach / std::max(1e-9, toMillimetres.col(d).norm());
      low[d] = std::max(0, static_cast<int>(std::floor(tip[d] - extent)));
      high[d] = std::min(mask.size[d] - 1, static_cast<int>(std::ceil(tip[d] + extent)));
    }
    std::vector<std::array<int, 3>> region;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int k = low[2]; k <= high[2]; ++k)
      for (int j = low[1]; j <= high[1]; ++j)
        for (int i = low[0]; i <= high[0]; ++i)
        {
          const size_t v = mask.index(i, j, k);
          if (fromTip.steps[v] != Distances::kUnreached &&
              (position({i, j, k}) - tipPosition).norm() <= reach &&
              fromTip.steps[v] * minimumStep <= 1.5 * reach)
          {
            region.push_back({i, j, k});
            mean += position({i, j, k});
          }
        }
    mean /= static_cast<double>(region.size());
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
    for (const auto& c : region)
    {
      const Eigen::Vector3d d = position(c) - mean;
      covariance += d * d.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
    Eigen::Vector3d direction = solver.eigenvectors().col(2);
    if ((tipPosition - mean).dot(direction) < 0.0)
    {
      direction = -direction;
    }
    double furthest = -std::numeric_limits<double>::infinity();
    for (const auto& c : region)
    {
      furthest = std::max(furthest, (position(c) - mean).dot(direction));
    }
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    size_t count = 0;
    for (const auto& c : region)
    {
      if ((position(c) - mean).dot(direction) >= furthest - stepLength)
      {
        sum += Eigen::Vector3d(c[0], c[1], c[2]);
        ++count;
      }
    }
    sum /= static_cast<double>(count);
    centres[e] = {sum.x(), sum.y(), sum.z()};
  }
  return centres;
}

} // namespace tubular
