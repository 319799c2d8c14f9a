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
  /// The end order is given (a table's end point): the correspondence never reverses it.
  bool orientationFixed = false;
};

/// The same surface with its ends swapped: x'(u0, u1) = x(-u0, h - u1), which keeps the frame
/// right-handed. Exact: the control points are permuted (i -> -i, j -> along - 1 - j).
spline::CylindricalSurface reversedSurface(const spline::CylindricalSurface& surface);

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
  /// The fold check grid has this many points per landmark of the run's densest landmark grid
  /// in each direction, at the same positions at every level (see foldCheckGrid()).
  int checkDensity = 2;
  /// An end order whose description length is within this of the other one's is reported as
  /// too close to call: 0.1 is what mu changes by when one mode's variance changes by 10 %.
  double orientationMargin = 0.1;
  int maxIterations = 400;
  /// Gradient-norm tolerance of the rigid stages as §3.7.3 gives it; level L uses it times
  /// 2^-L. Both are divided by sqrt(n_s - 1) before use (the printed gradient was that much too
  /// large, errata E1).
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
  /// Per subject: 1 when its surface is used with its ends swapped (reversedSurface()); empty
  /// means none. The poses refer to the surfaces as used.
  std::vector<char> reversed;
  bool isReversed(int subject) const
  {
    return subject < static_cast<int>(reversed.size()) && reversed[subject];
  }
};

/// The sample counts of the fold check (det J of the maps): `checkDensity` times the landmark
/// grid of the run's finest stage in each direction. The samples sit at fixed positions of the
/// domain, the same at every level, so a map accepted at one level is checked at the same
/// points after its (exact) refinement to the next.
struct FoldCheckGrid
{
  int around = 0;
  int along = 0;
};
FoldCheckGrid foldCheckGrid(const CorrespondenceSettings& settings, double length);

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
  /// The stage could not proceed (the error is in `stop`); the state before it was kept.
  bool failed = false;
  /// The det J barrier the stage used: settings.minimumDeterminant, lower when the stage's
  /// start was already closer to a fold (then said in the result's warnings).
  double barrier = 0.0;
};

/// How a subject's end order was decided: by the description length of the population with the
/// subject either way round, its rigid pose optimized for each.
struct OrientationReport
{
  bool reversed = false; // its ends swapped with respect to its prepared map
  bool fixed = false;    // given (a table's end point): measured, never turned
  /// mu with the other end order minus mu with the chosen one: >= 0 unless the order is given
  /// (negative then when the other order fits the population better); NaN when not measured
  /// (the rigid stage failed first).
  double margin = 0.0;
  /// margin >= settings.orientationMargin.
  bool clear = true;
};

struct CorrespondenceResult
{
  /// After the rigid stage and after each level that was kept.
  std::vector<CorrespondenceState> states;
  std::vector<StageReport> stages;
  /// Index of the subject the axes' signs were chosen against (errata E17).
  int reference = -1;
  /// Said when a level was undone by the fold safeguard (errata E5) or could not proceed.
  std::string note;
  /// Per subject, in the order of the subjects.
  std::vector<OrientationReport> orientations;
  /// What the user should know: a stage that failed or ran with a lower barrier, end orders
  /// too close to call.
  std::vector<std::string> warnings;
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

/// Where landmark k of subject i lands in that subject's own domain (its surface as given, i.e.
/// with a reversal undone): rho_i(rhobar(u_k)), angle wrapped into [0, 2 pi).
Eigen::Matrix<double, Eigen::Dynamic, 2> subjectParameters(const CorrespondenceState& state,
                                                           int subject, const LandmarkGrid& grid);

/// The subjects the way round a state uses them (those it reverses with their ends swapped): a
/// state's poses refer to these, e.g. for CorrespondenceObjective::landmarks().
std::vector<CorrespondenceSubject>
subjectsAsUsed(const std::vector<CorrespondenceSubject>& subjects,
               const CorrespondenceState& state);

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
  /// The det J barrier (settings.minimumDeterminant unless set).
  void setBarrier(double barrier) { barrier_ = barrier; }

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
  FoldCheckGrid check_;
  double barrier_ = 0.0;
};

/// mu of a population in which one subject's pose (rotation, translation, parameter rotation
/// and, on a level's grid, its deformation) is free and every other subject's landmarks are
/// fixed, with its gradient, in O(n_p n_s) per evaluation (the Gram matrix is updated, not
/// rebuilt): Eq. 3.27 or 3.29 for one subject. For the end-order decision, where each subject is
/// tried both ways round against the others.
class SubjectPoseObjective
{
public:
  /// `population`: the landmark matrix (3 n_p x n_s) on `landmarks`; column `subject` is
  /// replaced by the free subject's landmarks. `grid`: the level's reparameterization grid
  /// (null: rigid only); `global`, `globalParameters`: rhobar (null: identity). Keeps references
  /// to its arguments.
  SubjectPoseObjective(const LandmarkMatrix& population, int subject,
                       const CorrespondenceSubject& surface, const LandmarkGrid& landmarks,
                       const CorrespondenceSettings& settings, double translationScale,
                       const spline::ReparameterizationGrid* grid = nullptr,
                       const spline::ReparameterizationGrid* global = nullptr,
                       const Eigen::VectorXd& globalParameters = Eigen::VectorXd());
  /// quaternion, translation / scale, angle, then the deformation's parameters.
  int parameterCount() const;
  Eigen::VectorXd pack(const SubjectPose& pose) const;
  SubjectPose unpack(const Eigen::VectorXd& x) const;
  /// mu + (alpha_tau / n_s) (1 - |q|)^2 + (alpha_rho / n_s) eta(delta); +infinity when the
  /// deformation's det J falls below the barrier on the fold check grid.
  double operator()(const Eigen::VectorXd& x, Eigen::VectorXd& gradient);
  /// The free subject's landmarks (3 n_p) at a pose.
  Eigen::VectorXd landmarks(const SubjectPose& pose) const;
  void setBarrier(double barrier) { barrier_ = barrier; }

private:
  const LandmarkMatrix& population_;
  int subject_;
  const CorrespondenceSubject& surface_;
  const LandmarkGrid& landmarks_;
  const CorrespondenceSettings& settings_;
  double scale_;
  const spline::ReparameterizationGrid* grid_;
  Eigen::Matrix<double, Eigen::Dynamic, 2> at_; // rhobar(u_k)
  FoldCheckGrid check_;
  double barrier_;
  Eigen::VectorXd offset_;  // the fixed subjects' mean, subtracted for a well-conditioned Gram
  Eigen::MatrixXd centred_; // population - offset, column `subject` unused
  Eigen::MatrixXd gram_;    // centred_^T centred_, row and column `subject` filled per call
};

/// The uniformity objective of Eq. 5.13: xi_S of the mean landmark grid + alpha * eta(rhobar),
/// over rhobar's parameters, the subjects' poses held fixed.
class UniformityObjective
{
public:
  /// The weight alpha_rhobar, the threads, the fold check grid and barrier come from
  /// `settings` (settings.uniformityWeight, threads, foldCheckGrid(), minimumDeterminant).
  UniformityObjective(const std::vector<CorrespondenceSubject>& subjects,
                      const LandmarkGrid& landmarks, const spline::ReparameterizationGrid* grid,
                      const spline::ReparameterizationGrid& global,
                      const std::vector<SubjectPose>& poses,
                      const CorrespondenceSettings& settings);
  double operator()(const Eigen::VectorXd& x, Eigen::VectorXd& gradient);
  /// rhobar's det J below this on the check grid makes the objective +infinity
  /// (settings.minimumDeterminant unless set).
  void setBarrier(double value) { minimumDeterminant_ = value; }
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
  FoldCheckGrid check_;
  double minimumDeterminant_;
};

} // namespace tubular::shape
