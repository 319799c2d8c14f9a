#pragma once

#include <vtkSmartPointer.h>

#include <string>
#include <vector>

class vtkImageData;
class vtkMatrix4x4;

namespace tubular
{

/// What a read image file held, for reports.
struct ImageFileInfo
{
  std::string format;        // "NRRD", "NIfTI", "MetaImage", "DICOM"
  std::string componentType; // "int16", "uint8", "float", ...
  int fileDimension = 3;     // 2 for a single slice
  int sliceFiles = 1;        // files of a DICOM series
  std::string description;   // one line: format, size, spacing, type
};

/// True when `path` names an image this build reads: .nrrd .nhdr .nii .nii.gz .mha .mhd .dcm,
/// or a folder (a DICOM series).
bool isImagePath(const std::string& path);

/// Reads a scalar image through ITK: NRRD, NIfTI, MetaImage, a DICOM file, or a folder holding
/// a DICOM series (the series with the most slices when there are several). The voxels keep
/// their type; the image has origin 0 and spacing 1, and `ijkToRas` receives its placement (the
/// file's origin, spacing and direction, read in LPS by ITK, turned to RAS). A 2D file gives one
/// slice. Throws InvalidInputError naming the file when it is missing, unreadable, not a
/// supported format, or not a scalar image.
/// `seriesUid` picks one series of a DICOM folder (see listDicomSeries); "" takes the largest.
vtkSmartPointer<vtkImageData> readImage(const std::string& path, vtkMatrix4x4* ijkToRas,
                                        ImageFileInfo* info = nullptr,
                                        const std::string& seriesUid = "");

/// One series of a DICOM folder.
struct DicomSeriesInfo
{
  std::string uid;
  int files = 0;
};
/// The series a folder holds, largest first. Throws InvalidInputError when `folder` is not a
/// readable folder.
std::vector<DicomSeriesInfo> listDicomSeries(const std::string& folder);

/// Writes a scalar image with its placement: .nrrd and .nii.gz compressed, .nii, .mha and .mhd.
/// Atomic; throws InvalidInputError for an unsupported extension or type, or a failed write.
void writeImage(vtkImageData* image, vtkMatrix4x4* ijkToRas, const std::string& path);

} // namespace tubular
