// ITK's connected components and binary morphology on VoxelMask buffers. This translation unit
// sees ITK and never Eigen.
#include "Segmentation/MaskFilters.h"

#include "Core/Errors.h"

#include <itkBinaryDilateImageFilter.h>
#include <itkBinaryErodeImageFilter.h>
#include <itkConnectedComponentImageFilter.h>
#include <itkFlatStructuringElement.h>
#include <itkImage.h>
#include <itkImageRegionConstIterator.h>
#include <itkImportImageFilter.h>
#include <itkMacro.h>
#include <itkRelabelComponentImageFilter.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>

namespace tubular
{

namespace
{

using MaskImage = itk::Image<std::uint8_t, 3>;
using LabelImage = itk::Image<std::uint32_t, 3>;

// An ITK image over the mask's buffer (no copy; the mask must outlive it).
MaskImage::Pointer wrap(VoxelMask& mask)
{
  auto import = itk::ImportImageFilter<std::uint8_t, 3>::New();
  MaskImage::SizeType size;
  MaskImage::IndexType start;
  for (int d = 0; d < 3; ++d)
  {
    size[d] = static_cast<itk::SizeValueType>(mask.size[d]);
    start[d] = 0;
  }
  import->SetRegion(MaskImage::RegionType(start, size));
  import->SetImportPointer(mask.voxels.data(), mask.voxels.size(), false);
  import->Update();
  MaskImage::Pointer image = import->GetOutput();
  image->DisconnectPipeline();
  return image;
}

// Components relabelled 1..n by decreasing size (0 = background), with their sizes.
struct Components
{
  LabelImage::Pointer labels;
  std::vector<size_t> sizes;
};

Components label(VoxelMask& mask, size_t minimumVoxels = 0)
{
  auto connected = itk::ConnectedComponentImageFilter<MaskImage, LabelImage>::New();
  connected->SetInput(wrap(mask));
  connected->SetFullyConnected(false); // face neighbours only
  auto relabel = itk::RelabelComponentImageFilter<LabelImage, LabelImage>::New();
  relabel->SetInput(connected->GetOutput());
  relabel->SetSortByObjectSize(true);
  relabel->SetMinimumObjectSize(minimumVoxels);
  relabel->Update();
  Components result;
  result.labels = relabel->GetOutput();
  for (const auto size : relabel->GetSizeOfObjectsInPixels())
  {
    result.sizes.push_back(static_cast<size_t>(size));
  }
  return result;
}

// Keeps the voxels whose label is `keep` (0 clears the mask).
void keepLabel(VoxelMask& mask, const LabelImage* labels, std::uint32_t keep)
{
  const std::uint32_t* l = labels->GetBufferPointer();
  for (size_t v = 0; v < mask.voxels.size(); ++v)
  {
    mask.voxels[v] = keep != 0 && l[v] == keep ? 1 : 0;
  }
}

template <typename Work>
auto guarded(const char* step, Work work)
{
  try
  {
    return work();
  }
  catch (const itk::ExceptionObject& exception)
  {
    throw SolverError(std::string(step) + " failed in ITK: " + exception.GetDescription());
  }
}

} // namespace

std::vector<size_t> componentSizes(const VoxelMask& mask)
{
  VoxelMask copy = mask; // the filters take a non-const buffer
  return guarded("labelling connected components", [&] { return label(copy).sizes; });
}

size_t removeSmallComponents(VoxelMask& mask, size_t minimumVoxels)
{
  if (minimumVoxels <= 1 || mask.voxels.empty())
  {
    return 0;
  }
  return guarded("removing small components",
                 [&]
                 {
                   auto connected =
                       itk::ConnectedComponentImageFilter<MaskImage, LabelImage>::New();
                   connected->SetInput(wrap(mask));
                   connected->SetFullyConnected(false);
                   auto relabel = itk::RelabelComponentImageFilter<LabelImage, LabelImage>::New();
                   relabel->SetInput(connected->GetOutput());
                   relabel->SetMinimumObjectSize(minimumVoxels);
                   relabel->Update();
                   const std::uint32_t* l = relabel->GetOutput()->GetBufferPointer();
                   for (size_t v = 0; v < mask.voxels.size(); ++v)
                   {
                     mask.voxels[v] = l[v] != 0 ? 1 : 0;
                   }
                   return static_cast<size_t>(relabel->GetOriginalNumberOfObjects() -
                                              relabel->GetNumberOfObjects());
                 });
}

KeptComponent keepLargestComponent(VoxelMask& mask, bool avoidBorder)
{
  if (mask.voxels.empty())
  {
    return {};
  }
  return guarded("keeping the largest component",
                 [&]() -> KeptComponent
                 {
                   Components components = label(mask);
                   std::vector<char> touches(components.sizes.size() + 1, 0);
                   if (avoidBorder)
                   {
                     const std::uint32_t* l = components.labels->GetBufferPointer();
                     forEachBorderVoxel(mask, [&](size_t v) { touches[l[v]] = 1; });
                   }
                   for (std::uint32_t c = 1; c <= components.sizes.size(); ++c)
                   {
                     if (!touches[c])
                     {
                       keepLabel(mask, components.labels, c);
                       return {components.sizes[c - 1], components.sizes.size()};
                     }
                   }
                   keepLabel(mask, components.labels, 0);
                   return {0, components.sizes.size()};
                 });
}

KeptComponent keepInsideComponents(VoxelMask& mask, size_t minimumVoxels,
                                   std::vector<size_t>& sizes)
{
  sizes.clear();
  if (mask.voxels.empty())
  {
    return {};
  }
  return guarded("keeping the inside components",
                 [&]() -> KeptComponent
                 {
                   Components components = label(mask);
                   const std::uint32_t* l = components.labels->GetBufferPointer();
                   std::vector<char> keep(components.sizes.size() + 1, 1);
                   keep[0] = 0;
                   forEachBorderVoxel(mask, [&](size_t v) { keep[l[v]] = 0; });
                   bool first = true;
                   for (std::uint32_t c = 1; c <= components.sizes.size(); ++c)
                   {
                     if (keep[c] && (first || components.sizes[c - 1] >= minimumVoxels))
                     {
                       sizes.push_back(components.sizes[c - 1]);
                       first = false;
                     }
                     else
                     {
                       keep[c] = 0;
                     }
                   }
                   for (size_t v = 0; v < mask.voxels.size(); ++v)
                   {
                     mask.voxels[v] = keep[l[v]];
                   }
                   return {sizes.empty() ? 0 : sizes.front(), components.sizes.size()};
                 });
}

KeptComponent keepComponentAt(VoxelMask& mask, const std::array<int, 3>& voxel)
{
  if (!mask.inside(voxel[0], voxel[1], voxel[2]) || !mask.at(voxel[0], voxel[1], voxel[2]))
  {
    return {};
  }
  return guarded(
      "keeping the seeded component",
      [&]
      {
        Components components = label(mask);
        const std::uint32_t c =
            components.labels->GetBufferPointer()[mask.index(voxel[0], voxel[1], voxel[2])];
        keepLabel(mask, components.labels, c);
        return KeptComponent{components.sizes[c - 1], components.sizes.size()};
      });
}

size_t fillCavities(VoxelMask& mask)
{
  // The unset voxels the outer layer reaches through face neighbours are outside; the rest is
  // enclosed.
  if (mask.voxels.empty())
  {
    return 0;
  }
  const std::vector<std::uint8_t> outside = reachedFromBorder(mask, 0);
  size_t filled = 0;
  for (size_t v = 0; v < mask.voxels.size(); ++v)
  {
    if (!mask.voxels[v] && !outside[v])
    {
      mask.voxels[v] = 1;
      ++filled;
    }
  }
  return filled;
}

void closeMask(VoxelMask& mask, int iterations)
{
  if (iterations <= 0 || mask.voxels.empty())
  {
    return;
  }
  guarded("closing the mask",
          [&]
          {
            // n dilations by the face neighbours add the voxels within n steps: an octahedron of
            // radius n, used here as one structuring element.
            using KernelImage = itk::Image<bool, 3>;
            auto kernelImage = KernelImage::New();
            KernelImage::SizeType size;
            size.Fill(2 * iterations + 1);
            kernelImage->SetRegions(size);
            kernelImage->Allocate();
            for (int z = 0; z <= 2 * iterations; ++z)
            {
              for (int y = 0; y <= 2 * iterations; ++y)
              {
                for (int x = 0; x <= 2 * iterations; ++x)
                {
                  const int steps = std::abs(x - iterations) + std::abs(y - iterations) +
                                    std::abs(z - iterations);
                  kernelImage->SetPixel({{x, y, z}}, steps <= iterations);
                }
              }
            }
            using Kernel = itk::FlatStructuringElement<3>;
            const Kernel kernel = Kernel::FromImage(kernelImage);
            auto dilate = itk::BinaryDilateImageFilter<MaskImage, MaskImage, Kernel>::New();
            dilate->SetInput(wrap(mask));
            dilate->SetKernel(kernel);
            dilate->SetForegroundValue(1);
            dilate->SetBackgroundValue(0);
            auto erode = itk::BinaryErodeImageFilter<MaskImage, MaskImage, Kernel>::New();
            erode->SetInput(dilate->GetOutput());
            erode->SetKernel(kernel);
            erode->SetForegroundValue(1);
            erode->SetBackgroundValue(0);
            erode->SetBoundaryToForeground(false);
            erode->Update();
            std::memcpy(mask.voxels.data(), erode->GetOutput()->GetBufferPointer(),
                        mask.voxels.size());
            return 0;
          });
}

} // namespace tubular
