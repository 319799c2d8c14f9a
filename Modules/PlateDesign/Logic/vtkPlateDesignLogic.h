#pragma once

#include <vtkObject.h>

#include <atomic>
#include <string>

class vtkTubularParameterNode;
class vtkTubularPlateSetNode;

/// The logic of the PlateDesign module: from a TubularSSM model folder and a region of contact
/// (ROC) on its mean, a small set of fixation-plate shapes that fit the whole population. The
/// ROC of every subject comes through the correspondence; the ROCs are aligned rigidly (no
/// scaling: plates come in sizes) and clustered by k-means for every plate count, with the
/// fitting errors E50, E90 and E100 (mm). Writes clusters.csv, fit.csv, subject-fit.csv, the
/// templates (plate-<k>.vtp, plates.vtp), printable solids (solid-<k>.stl), pictures and
/// index.html. No GUI code.
///
/// Progress: vtkCommand::ProgressEvent with a double* in [0, 1]; GetProgressText() names the
/// stage.
class vtkPlateDesignLogic : public vtkObject
{
public:
  static vtkPlateDesignLogic* New();
  vtkTypeMacro(vtkPlateDesignLogic, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Names of the settings on the parameter node (values are strings).
  static constexpr const char* RegionBoxParameter = "RegionBox";     // a0,a1,t0,t1
  static constexpr const char* RegionMaskParameter = "RegionMask";   // point array of model.vtp
  static constexpr const char* RegionCurveParameter = "RegionCurve"; // .mrk.json
  static constexpr const char* PlatesParameter = "Plates";           // default 4
  static constexpr const char* MaxPlatesParameter = "MaxPlates";     // default 20
  static constexpr const char* RestartsParameter = "Restarts";       // default 10
  static constexpr const char* SeedParameter = "Seed";               // default 1
  static constexpr const char* ThicknessParameter = "Thickness";     // mm, default 2
  static constexpr const char* GapParameter = "Gap";                 // mm, default 0
  static constexpr const char* PicturesParameter = "Pictures";       // true | false

  /// Fills `parameters` with the default settings (keeps values already set).
  void SetDefaultParameters(vtkTubularParameterNode* parameters);
  /// The names of every setting above, separated by commas.
  static const char* GetParameterNames();

  /// Designs the plates for the model in `modelFolder` into `outputFolder` (new, empty, or
  /// written by PlateDesign before) and puts the templates in `plates` (may be nullptr; one
  /// surface, cell array PlateId). Returns false with GetErrorMessage() naming the input when
  /// the model folder, the region or a setting is bad; then nothing is written.
  bool DesignPlates(const char* modelFolder, vtkTubularParameterNode* parameters,
                    const char* outputFolder, vtkTubularPlateSetNode* plates = nullptr);

  /// Asks a running DesignPlates() to stop; it then fails with "cancelled", writing nothing.
  void Cancel() { this->CancelRequested = true; }

  const char* GetErrorMessage() const { return this->ErrorMessage.c_str(); }
  const char* GetReport() const { return this->Report.c_str(); }
  const char* GetProgressText() const { return this->ProgressText.c_str(); }
  double GetProgress() const { return this->Progress; }
  vtkGetMacro(NumberOfSubjects, int);
  vtkGetMacro(NumberOfRegionLandmarks, int);
  /// E50, E90, E100 (mm) of the chosen plate count.
  vtkGetMacro(E50, double);
  vtkGetMacro(E90, double);
  vtkGetMacro(E100, double);

protected:
  vtkPlateDesignLogic() = default;
  ~vtkPlateDesignLogic() override = default;

private:
  std::string ErrorMessage;
  std::string Report;
  std::string ProgressText;
  double Progress = 0.0;
  int NumberOfSubjects = 0;
  int NumberOfRegionLandmarks = 0;
  double E50 = 0.0, E90 = 0.0, E100 = 0.0;
  std::atomic<bool> CancelRequested{false};

  vtkPlateDesignLogic(const vtkPlateDesignLogic&) = delete;
  void operator=(const vtkPlateDesignLogic&) = delete;
};
