#include "IO/ImageConversion.h"

#include <vtkImageData.h>
#include <vtkMatrix4x4.h>

#include <cstring>

namespace tubular
{

vtkSmartPointer<vtkImageData> toImageData(const phantoms::VoxelImage& image, vtkMatrix4x4* ijkToRas)
{
  auto result = vtkSmartPointer<vtkImageData>::New();
  result->SetDimensions(image.size[0], image.size[1], image.size[2]);
  result->AllocateScalars(VTK_SHORT, 1);
  std::memcpy(result->GetScalarPointer(), image.values.data(),
              image.values.size() * sizeof(std::int16_t));
  for (int r = 0; r < 4; ++r)
  {
    for (int c = 0; c < 4; ++c)
    {
      ijkToRas->SetElement(r, c, image.ijkToRas(r, c));
    }
  }
  return result;
}

} // namespace tubular
