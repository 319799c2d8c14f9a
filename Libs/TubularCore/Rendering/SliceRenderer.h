#pragma once

#include <vtkImageData.h>
#include <vtkMatrix4x4.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <string>
#include <vector>

namespace tubular
{

/// One panel of a slice figure: a slice of a volume in grey values, with the outline of a
/// surface where the slice plane cuts it.
struct SlicePanel
{
  vtkSmartPointer<vtkImageData> image; // origin 0, spacing 1, placed by ijkToRas
  vtkSmartPointer<vtkMatrix4x4> ijkToRas;
  int axis = 1;           // the IJK axis across the slice (with an identity direction: 0 sagittal,
                          // 1 coronal, 2 axial)
  int index = -1;         // the slice; -1 takes the middle one
  double window = 1500.0; // grey values: level - window/2 is black, level + window/2 white
  double level = -300.0;
  vtkSmartPointer<vtkPolyData> outline; // RAS; drawn where the slice plane cuts it
  std::string title;
};

/// Renders the panels side by side into a PNG of width x height pixels, each slice as a
/// radiologist reads it (coronal from the front and axial from the feet, the patient's right on
/// the left; sagittal from the patient's left), superior (or, for axial slices, anterior) up. Needs
/// an X display (e.g. xvfb-run). Throws InvalidInputError for a bad panel or an unwritable file.
void renderSlicePanels(const std::vector<SlicePanel>& panels, int width, int height,
                       const std::string& path);

} // namespace tubular
