#pragma once

// Groupwise correspondence of parameterized tubes by minimum description length (thesis
// chapter 3 and §5.4.4, with the SSM section of the errata): every subject is a cylindrical
// B-spline surface on the common domain [0, 2 pi) x [0, h]; its landmarks are
//   y_ik = R(q_i / |q_i|) (x_i(rho_i(rhobar(u_k))) - c_i) + t_i,
// with rho_i(u) = u + (phi_i, 0) + B-spline displacement (Eq. 3.30) and rhobar the global
// reparameterization for uniform sampling (§5.4.4). The stages: principal axes (§3.5.1,
// errata E17), parameter rotations (Eq. 3.26), full rigid alignment (Eq. 3.27, errata E10),
// then the non-rigid levels (Eq. 3.29) with a uniformity step (Eq. 5.13, errata E11) before and
// after each.

#include "Core/Progress.h"
#include "Mesh/TriangleMesh.h"
#include "Shape/Minimizer.h"
#include "Shape/ShapeModel.h"
#include "Spline/CylindricalSurface.h"
#include "Spline/Reparameterization.h"

#include <Eigen/Core>

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace tubular::shape
{

/// One subject as the correspondence sees it: its smooth surface on the common domain.
struct CorrespondenceSubject
{
  spline::CylindricalSurface surface;
  /// The area-weighted centroid the rotation turns about (set by prepareSubjects()).
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
};

/// The transformation of one subject.
struct SubjectPose
{
  Eigen::Vector4d quaternion = Eigen::Vector4d(1.0, 0.0, 0.0, 0.0); // (w, x, y, z)
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();            // mm
  double angle = 0.0;                                               // Eq. 3.24
  /// Free parameters of the displacement on the current level's grid (empty: none).
  Eigen::VectorXd deformation;
};

/// The landmark locations u_k: a regular grid of `around` x `along` points, axial from 0 to h
/// (both ends included), about square in the cylinder's metric.
struct LandmarkGrid
{
  int around = 0;
  int along = 0;
  double length = 0.0;
  Eigen::Matrix<double, Eigen::Dynamic, 2> parameters; // row j * around + i
  int count() const { return around * along; }
  /// The grid's triangles (two per cell, closed around).
  Faces faces() const;
};

/// The grid of about `count` landmarks on [0, 2 pi) x [0, h].
LandmarkGrid landmarkGrid(int count, double length);

/// Symmetric stretch xi_S (Eq. 5.10, singular values normalized by the areas) of the
/// triangulated grid whose vertex k sits at parameter u_k of `grid` and at `points` row k; with
/// `gradient`, d xi_S / d points (per triangle the closed form of errata E11).
double gridStretch(const LandmarkGrid& grid, const Eigen::Matrix<double, Eigen::Dynamic, 3>& points,
                   Eigen::Matrix<double, Eigen::Dynamic, 3>* gradient = nullptr);

struct CorrespondenceSettings
{
  /// lambda_c per landmark, mm^2 (errata E2).
  double cutoff = 0.01;
  /// alpha_tau: the quaternion gauge penalty (errata E10: any value >= 1 works).
  double rotationPenalty = 10.0;
  /// alpha_rho of Eq. 3.29.
  double deformationWeight = 0.2;
  /// alpha_rhobar of Eq. 5.13, calibrated as errata E11 says.
  double uniformityWeight = 1e-3;
  bool uniformSampling = true;
  int levels = 3;
  /// n_p at level 1 (n_p = landmarks * 4^(L - 1)).
  int landmarks = 250;
  /// n_p of the rigid stage.
  int rigidLandmarks = 1000;
  /// A level whose maps reach a smaller det J on the check grid is undone (errata E5).
  double minimumDeterminant = 0.05;
  /// The fold check grid has this many points per landmark in each direction.
  int checkDensity = 2;
  int maxIterations = 400;
  /// Gradient-norm tolerance of the rigid stages; level L uses it times 2^-L (§3.7.3).
  double gradientTolerance = 0.01;
  int threads = 0;
  ProgressCallback progress;
  /// Return false to cancel; checked between objective evaluations.
  std::function<bool()> keepGoing;
};

/// Where one stage left every subject.
struct CorrespondenceState
{
  std::string stage; // "rigid", "level-1", ...
  int level = 0;     // 0 for the rigid stage
  std::vector<SubjectPose> poses;
  Eigen::VectorXd global; // rhobar's free parameters on the level's grid (empty: identity)
};

struct StageReport
{
  std::string name;
  double descriptionLength = 0.0;
  double descriptionLengthBefore = 0.0;
  int landmarks = 0;
  int iterations = 0;
  int evaluations = 0;
  double gradientNorm = 0.0;
  double seconds = 0.0;
  double secondsPerEvaluation = 0.0;
  /// Smallest det J of the subjects' maps on the check grid (1 for the rigid stages).
  double minimumDeterminant = 1.0;
  /// Mean symmetric stretch of the mean surface on the landmark grid, before and after.
  double meanStretchBefore = 0.0;
  double meanStretch = 0.0;
  std::string stop;
};

struct CorrespondenceResult
{
  /// After the rigid stage and after each level that was kept.
  std::vector<CorrespondenceState> states;
  std::vector<StageReport> stages;
  /// Index of the subject the axes' signs were chosen against (errata E17).
  int reference = -1;
  /// Said when a level was undone by the fold safeguard (errata E5).
  std::string note;
  bool cancelled = false;
  const CorrespondenceState& final() const { return states.back(); }
};

/// Area-weighted centroid and covariance of a surface (errata E17: independent of the meshing).
void areaMoments(const TriangleMesh& mesh, Eigen::Vector3d& centroid, Eigen::Matrix3d& covariance);

/// The rotation (rows: principal directions, largest variance first, determinant +1) of a
/// covariance.
Eigen::Matrix3d principalRotation(const Eigen::Matrix3d& covariance);

/// Sets each subject's centre (area-weighted centroid of its surface).
void prepareSubjects(std::vector<CorrespondenceSubject>& subjects);

/// The whole correspondence. Throws InvalidInputError for fewer than 3 subjects or surfaces of
/// different lengths.
CorrespondenceResult optimizeCorrespondence(const std::vector<CorrespondenceSubject>& subjects,
                                            const CorrespondenceSettings& settings = {});

/// The reparameterization grid of a state (none for the rigid stage).
std::optional<spline::ReparameterizationGrid> stateGrid(const CorrespondenceState& state,
                                                        double length);

/// Where landmark k of subject i lands in that subject's own domain: rho_i(rhobar(u_k)), angle
/// wrapped into [0, 2 pi).
Eigen::Matrix<double, Eigen::Dynamic, 2> subjectParameters(const CorrespondenceState& state,
                                                           int subject, const LandmarkGrid& grid);

/// The rigid map x -> R (x - c) + t of a pose (4 x 4, row-major meaning: rows of the matrix).
Eigen::Matrix4d poseMatrix(const SubjectPose& pose, const Eigen::Vector3d& centre);

/// The objective of Eqs. 3.26, 3.27 and 3.29 over the blocks a stage frees, with its gradient.
class CorrespondenceObjective
{
public:
  enum Block
  {
    Rotation = 1,
    Translation = 2,
    Angle = 4,
    Deformation = 8,
    Global = 16 // rhobar's parameters (held fixed by the stages; freed for tests)
  };

  /// `grid`: the level's reparameterization grid (null: no deformation); `global`: rhobar's
  /// grid (null: identity). Keeps references to its arguments.
  CorrespondenceObjective(const std::vector<CorrespondenceSubject>& subjects,
                          const LandmarkGrid& landmarks, const spline::ReparameterizationGrid* grid,
                          const spline::ReparameterizationGrid* global,
                          const CorrespondenceSettings& settings, int blocks);

  /// Translations are optimized in units of this length (errata E10).
  void setTranslationScale(double scale) { translationScale_ = scale; }
  double translationScale() const { return translationScale_; }

  int parameterCount() const;
  /// Poses (and rhobar's parameters) <-> the optimizer's vector; blocks not freed stay as set.
  Eigen::VectorXd pack(const std::vector<SubjectPose>& poses, const Eigen::VectorXd& global) const;
  void unpack(const Eigen::VectorXd& x, std::vector<SubjectPose>& poses,
              Eigen::VectorXd& global) const;

  /// The fixed parts of the state (the blocks not freed are read from here).
  void setState(const std::vector<SubjectPose>& poses, const Eigen::VectorXd& global);

  /// mu + (alpha_tau / n_s) sum (1 - |q|)^2 + (alpha_rho / n_s) sum eta(delta_i); +infinity when
  /// det J of a map falls below settings.minimumDeterminant on the check grid (errata E5: the
  /// line search then shrinks its step, so no accepted state is folded or close to it).
  double operator()(const Eigen::VectorXd& x, Eigen::VectorXd& gradient);

  /// The landmark matrix (3 n_p x n_s) of a state.
  LandmarkMatrix landmarks(const std::vector<SubjectPose>& poses,
                           const Eigen::VectorXd& global) const;
  /// mu alone at a state.
  double descriptionLength(const std::vector<SubjectPose>& poses,
                           const Eigen::VectorXd& global) const;
  /// The smallest det J of the subjects' deformations on the check grid.
  double minimumDeterminant(const std::vector<SubjectPose>& poses) const;

  ~CorrespondenceObjective();

private:
  struct Workspace;
  const std::vector<CorrespondenceSubject>& subjects_;
  const LandmarkGrid& landmarks_;
  const spline::ReparameterizationGrid* grid_;
  const spline::ReparameterizationGrid* global_;
  const CorrespondenceSettings& settings_;
  int blocks_;
  std::unique_ptr<Workspace> work_; // buffers reused from one evaluation to the next
  double translationScale_ = 1.0;
  std::vector<SubjectPose> poses_;
  Eigen::VectorXd globalParameters_;
  int perSubject_ = 0;
};

/// The uniformity objective of Eq. 5.13: xi_S of the mean landmark grid + alpha * eta(rhobar),
/// over rhobar's parameters, the subjects' poses held fixed.
class UniformityObjective
{
public:
  UniformityObjective(const std::vector<CorrespondenceSubject>& subjects,
                      const LandmarkGrid& landmarks, const spline::ReparameterizationGrid* grid,
                      const spline::ReparameterizationGrid& global,
                      const std::vector<SubjectPose>& poses, double weight, int threads);
  double operator()(const Eigen::VectorXd& x, Eigen::VectorXd& gradient);
  /// rhobar's det J below this on the check grid makes the objective +infinity.
  void setMinimumDeterminant(double value) { minimumDeterminant_ = value; }
  /// xi_S of the mean alone.
  double meanStretch(const Eigen::VectorXd& x) const;

private:
  const std::vector<CorrespondenceSubject>& subjects_;
  const LandmarkGrid& landmarks_;
  const spline::ReparameterizationGrid* grid_;
  const spline::ReparameterizationGrid& global_;
  const std::vector<SubjectPose>& poses_;
  double weight_;
  int threads_;
  double minimumDeterminant_ = 0.05;
};

} // namespace tubular::shape
