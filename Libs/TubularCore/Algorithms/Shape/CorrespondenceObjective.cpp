// The objectives of the correspondence: description length over the stage's blocks (Eqs. 3.26,
// 3.27, 3.29 with errata E1, E2, E8, E10) and the uniformity of the mean's sampling (Eq. 5.13 with
// errata E11), with their gradients.

#include "Core/Errors.h"
#include "Core/Parallel.h"
#include "Parameterization/CylindricalMap.h"
#include "Shape/Correspondence.h"
#include "Shape/RigidTransform.h"
#include "Spline/CubicBSpline.h"

#include <Eigen/LU>

#include <cmath>
#include <limits>

namespace tubular::shape
{

using spline::Displacement;
using spline::ReparameterizationGrid;

LandmarkGrid landmarkGrid(int count, double length)
{
  if (count < 12 || !(length > 0.0) || !std::isfinite(length))
  {
    throw InvalidInputError("a landmark grid needs at least 12 landmarks and a positive length");
  }
  LandmarkGrid grid;
  grid.length = length;
  // along - 1 axial cells of h / (along - 1) against around cells of 2 pi / around.
  grid.around = std::max(4, static_cast<int>(std::lround(std::sqrt(count * kTwoPi / length))));
  grid.along = std::max(3, static_cast<int>(std::lround(static_cast<double>(count) / grid.around)));
  grid.parameters.resize(grid.count(), 2);
  for (int j = 0; j < grid.along; ++j)
  {
    for (int i = 0; i < grid.around; ++i)
    {
      grid.parameters(j * grid.around + i, 0) = i * kTwoPi / grid.around;
      grid.parameters(j * grid.around + i, 1) = length * j / (grid.along - 1);
    }
  }
  return grid;
}

Faces LandmarkGrid::faces() const
{
  Faces F(2 * around * (along - 1), 3);
  int f = 0;
  for (int j = 0; j + 1 < along; ++j)
  {
    for (int i = 0; i < around; ++i)
    {
      const int a = j * around + i, b = j * around + (i + 1) % around;
      const int c = (j + 1) * around + (i + 1) % around, d = (j + 1) * around + i;
      F.row(f++) << a, b, c;
      F.row(f++) << a, c, d;
    }
  }
  return F;
}

double gridStretch(const LandmarkGrid& grid, const Eigen::Matrix<double, Eigen::Dynamic, 3>& points,
                   Eigen::Matrix<double, Eigen::Dynamic, 3>* gradient)
{
  // Per triangle, with F the parameter edges and E the surface edges, G = F^-T E^T E F^-1 is the
  // metric of the map from the cylinder to the surface. xi_S of Eq. 5.10 is symmetric under
  // inversion of the singular values, so with the area normalization c^2 = A_C / A_M:
  //   xi_S = (sqrt 2 / 4) / A_M sum_t a_t sqrt(det G) (c sqrt(tr G) + sqrt(tr G) / (c sqrt(det G)))
  //        = (sqrt 2 / 4) [sqrt(A_C) A_M^-3/2 S1 + A_M^-1/2 S2 / sqrt(A_C)],
  // S1 = sum a_t sqrt(tr G det G), S2 = sum a_t sqrt(tr G), a_t the parameter area.
  const Faces F = grid.faces();
  const int faces = static_cast<int>(F.rows());
  const double areaC = kTwoPi * grid.length;
  struct Face
  {
    double a, trG, detG, r1, r2;
    Eigen::Matrix<double, 3, 2> E;
    Eigen::Matrix2d H, EtEInverse;
  };
  std::vector<Face> data(faces);
  double S1 = 0.0, S2 = 0.0, areaM = 0.0;
  for (int f = 0; f < faces; ++f)
  {
    // Faces come two per cell, row by row; the last cell of a row closes the circle, and its
    // corners of column 0 sit at angle 2 pi.
    const bool closing = (f / 2) % grid.around == grid.around - 1;
    Eigen::Vector2d U[3];
    for (int k = 0; k < 3; ++k)
    {
      U[k] = grid.parameters.row(F(f, k)).transpose();
      if (closing && F(f, k) % grid.around == 0)
      {
        U[k](0) += kTwoPi;
      }
    }
    Eigen::Matrix2d Fm;
    Fm.col(0) = U[1] - U[0];
    Fm.col(1) = U[2] - U[0];
    const double detF = Fm.determinant();
    Face& d = data[f];
    d.a = 0.5 * std::abs(detF);
    const Eigen::Matrix2d Finv = Fm.inverse();
    d.H = Finv * Finv.transpose();
    d.E.col(0) = (points.row(F(f, 1)) - points.row(F(f, 0))).transpose();
    d.E.col(1) = (points.row(F(f, 2)) - points.row(F(f, 0))).transpose();
    const Eigen::Matrix2d EtE = d.E.transpose() * d.E;
    const double detEtE = EtE.determinant();
    if (!(detEtE > 1e-300) || !std::isfinite(detEtE))
    {
      return std::numeric_limits<double>::infinity();
    }
    d.EtEInverse = EtE.inverse();
    d.trG = (EtE * d.H).trace();
    d.detG = detEtE / (detF * detF);
    d.r1 = std::sqrt(d.trG * d.detG);
    d.r2 = std::sqrt(d.trG);
    S1 += d.a * d.r1;
    S2 += d.a * d.r2;
    areaM += d.a * std::sqrt(d.detG);
  }
  const double k = std::sqrt(2.0) / 4.0;
  const double rootC = std::sqrt(areaC);
  const double value =
      k * (rootC * std::pow(areaM, -1.5) * S1 + std::pow(areaM, -0.5) * S2 / rootC);
  if (gradient)
  {
    gradient->setZero(points.rows(), 3);
    const double c1 = k * rootC * std::pow(areaM, -1.5);
    const double c2 = k * std::pow(areaM, -0.5) / rootC;
    const double cA =
        k * (-1.5 * rootC * std::pow(areaM, -2.5) * S1 - 0.5 * std::pow(areaM, -1.5) * S2 / rootC);
    for (int f = 0; f < faces; ++f)
    {
      const Face& d = data[f];
      const Eigen::Matrix<double, 3, 2> dTr = 2.0 * d.E * d.H;
      const Eigen::Matrix<double, 3, 2> dDet = 2.0 * d.detG * d.E * d.EtEInverse;
      const Eigen::Matrix<double, 3, 2> dR1 = (d.detG * dTr + d.trG * dDet) / (2.0 * d.r1);
      const Eigen::Matrix<double, 3, 2> dR2 = dTr / (2.0 * d.r2);
      const Eigen::Matrix<double, 3, 2> dA = d.a * dDet / (2.0 * std::sqrt(d.detG));
      const Eigen::Matrix<double, 3, 2> dE = c1 * d.a * dR1 + c2 * d.a * dR2 + cA * dA;
      gradient->row(F(f, 1)) += dE.col(0).transpose();
      gradient->row(F(f, 2)) += dE.col(1).transpose();
      gradient->row(F(f, 0)) -= (dE.col(0) + dE.col(1)).transpose();
    }
  }
  return value;
}

Eigen::Matrix4d poseMatrix(const SubjectPose& pose, const Eigen::Vector3d& centre)
{
  const Eigen::Matrix3d R = rotationOfQuaternion(pose.quaternion);
  Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
  M.topLeftCorner<3, 3>() = R;
  M.topRightCorner<3, 1>() = pose.translation - R * centre;
  return M;
}

namespace
{

// Where the landmarks sit after rhobar, with its Jacobian.
struct GlobalSamples
{
  Eigen::Matrix<double, Eigen::Dynamic, 2> value;
  std::vector<Eigen::Matrix2d> jacobian;
};

void globalSamples(const LandmarkGrid& landmarks, const ReparameterizationGrid* global,
                   const Eigen::VectorXd& parameters, GlobalSamples& out)
{
  out.value = landmarks.parameters;
  out.jacobian.assign(landmarks.count(), Eigen::Matrix2d::Identity());
  if (global && parameters.size() == global->parameterCount())
  {
    const Displacement d = global->expand(parameters);
    for (int k = 0; k < landmarks.count(); ++k)
    {
      const auto m = global->map(d, landmarks.parameters(k, 0), landmarks.parameters(k, 1));
      out.value.row(k) = m.value.transpose();
      out.jacobian[k] = m.jacobian;
    }
  }
}

GlobalSamples globalSamples(const LandmarkGrid& landmarks, const ReparameterizationGrid* global,
                            const Eigen::VectorXd& parameters)
{
  GlobalSamples out;
  globalSamples(landmarks, global, parameters, out);
  return out;
}

// One subject's landmarks and what their gradient needs.
struct SubjectSamples
{
  Eigen::Matrix<double, Eigen::Dynamic, 3> centred; // x - c
  Eigen::Matrix<double, Eigen::Dynamic, 3> dAngle, dAxial;
  std::vector<Eigen::Matrix2d> jacobian; // d rho_i / d ubar
};

void subjectSamples(const CorrespondenceSubject& subject, const SubjectPose& pose,
                    const ReparameterizationGrid* grid, const GlobalSamples& at, bool derivatives,
                    SubjectSamples& s)
{
  const int n = static_cast<int>(at.value.rows());
  s.centred.resize(n, 3);
  if (derivatives)
  {
    s.dAngle.resize(n, 3);
    s.dAxial.resize(n, 3);
    s.jacobian.resize(n);
  }
  const bool deformed = grid && pose.deformation.size() == grid->parameterCount();
  Displacement d;
  if (deformed)
  {
    d = grid->expand(pose.deformation);
  }
  for (int k = 0; k < n; ++k)
  {
    Eigen::Vector2d v = at.value.row(k).transpose();
    Eigen::Matrix2d J = Eigen::Matrix2d::Identity();
    if (deformed)
    {
      const auto m = grid->map(d, v(0), v(1));
      v = m.value;
      J = m.jacobian;
    }
    v(0) += pose.angle;
    Eigen::Vector3d d0, d1;
    const Eigen::Vector3d x = subject.surface.point(v(0), v(1), d0, d1);
    s.centred.row(k) = (x - subject.centre).transpose();
    if (derivatives)
    {
      s.dAngle.row(k) = d0.transpose();
      s.dAxial.row(k) = d1.transpose();
      s.jacobian[k] = J;
    }
  }
}

SubjectSamples subjectSamples(const CorrespondenceSubject& subject, const SubjectPose& pose,
                              const ReparameterizationGrid* grid, const GlobalSamples& at,
                              bool derivatives)
{
  SubjectSamples s;
  subjectSamples(subject, pose, grid, at, derivatives, s);
  return s;
}

double deformationDeterminant(const ReparameterizationGrid& grid, const SubjectPose& pose,
                              const FoldCheckGrid& check)
{
  if (pose.deformation.size() != grid.parameterCount())
  {
    return 1.0;
  }
  return grid.minimumJacobianDeterminant(grid.expand(pose.deformation), check.around, check.along);
}

} // namespace

struct CorrespondenceObjective::Workspace
{
  GlobalSamples at;
  std::vector<SubjectSamples> samples;
  LandmarkMatrix X;
  Eigen::MatrixXd G;
  DescriptionLengthWorkspace dl;
  std::vector<Eigen::Matrix<double, Eigen::Dynamic, 2>> globalGradients;
};

CorrespondenceObjective::~CorrespondenceObjective() = default;

FoldCheckGrid foldCheckGrid(const CorrespondenceSettings& settings, double length)
{
  const int finest =
      settings.levels > 0
          ? std::max(settings.rigidLandmarks, settings.landmarks << (2 * (settings.levels - 1)))
          : settings.rigidLandmarks;
  const LandmarkGrid grid = landmarkGrid(finest, length);
  const int density = std::max(1, settings.checkDensity);
  return {density * grid.around, density * grid.along};
}

spline::CylindricalSurface reversedSurface(const spline::CylindricalSurface& surface)
{
  // beta(-u0 / D0 - i) = beta(u0 / D0 - (-i)) and beta((h - u1) / D1 - j) =
  // beta(u1 / D1 - (along - 1 - j)): the control point (i, j) moves to (-i, along - 1 - j).
  spline::CylindricalSurface out = surface;
  for (int i = 0; i < surface.around; ++i)
  {
    for (int j = -1; j <= surface.along; ++j)
    {
      out.control.row(
          out.controlIndex(spline::wrapIndex(-i, surface.around), surface.along - 1 - j)) =
          surface.control.row(surface.controlIndex(i, j));
    }
  }
  return out;
}

CorrespondenceObjective::CorrespondenceObjective(const std::vector<CorrespondenceSubject>& subjects,
                                                 const LandmarkGrid& landmarks,
                                                 const ReparameterizationGrid* grid,
                                                 const ReparameterizationGrid* global,
                                                 const CorrespondenceSettings& settings, int blocks)
    : subjects_(subjects), landmarks_(landmarks), grid_(grid), global_(global), settings_(settings),
      blocks_(blocks), work_(std::make_unique<Workspace>()),
      check_(foldCheckGrid(settings, landmarks.length)), barrier_(settings.minimumDeterminant)
{
  if (!grid_)
  {
    blocks_ &= ~Deformation;
  }
  if (!global_)
  {
    blocks_ &= ~Global;
  }
  perSubject_ = ((blocks_ & Rotation) ? 4 : 0) + ((blocks_ & Translation) ? 3 : 0) +
                ((blocks_ & Angle) ? 1 : 0) +
                ((blocks_ & Deformation) ? grid_->parameterCount() : 0);
  poses_.assign(subjects.size(), SubjectPose{});
  if (grid_)
  {
    for (auto& pose : poses_)
    {
      pose.deformation = Eigen::VectorXd::Zero(grid_->parameterCount());
    }
  }
}

int CorrespondenceObjective::parameterCount() const
{
  return perSubject_ * static_cast<int>(subjects_.size()) +
         ((blocks_ & Global) ? global_->parameterCount() : 0);
}

void CorrespondenceObjective::setState(const std::vector<SubjectPose>& poses,
                                       const Eigen::VectorXd& global)
{
  poses_ = poses;
  globalParameters_ = global;
}

Eigen::VectorXd CorrespondenceObjective::pack(const std::vector<SubjectPose>& poses,
                                              const Eigen::VectorXd& global) const
{
  Eigen::VectorXd x(parameterCount());
  int at = 0;
  for (const SubjectPose& pose : poses)
  {
    if (blocks_ & Rotation)
    {
      x.segment<4>(at) = pose.quaternion;
      at += 4;
    }
    if (blocks_ & Translation)
    {
      x.segment<3>(at) = pose.translation / translationScale_;
      at += 3;
    }
    if (blocks_ & Angle)
    {
      x(at++) = pose.angle;
    }
    if (blocks_ & Deformation)
    {
      const int n = grid_->parameterCount();
      x.segment(at, n) = pose.deformation.size() == n ? pose.deformation : Eigen::VectorXd::Zero(n);
      at += n;
    }
  }
  if (blocks_ & Global)
  {
    const int n = global_->parameterCount();
    x.segment(at, n) = global.size() == n ? global : Eigen::VectorXd::Zero(n);
  }
  return x;
}

void CorrespondenceObjective::unpack(const Eigen::VectorXd& x, std::vector<SubjectPose>& poses,
                                     Eigen::VectorXd& global) const
{
  poses = poses_;
  global = globalParameters_;
  int at = 0;
  for (SubjectPose& pose : poses)
  {
    if (blocks_ & Rotation)
    {
      pose.quaternion = x.segment<4>(at);
      at += 4;
    }
    if (blocks_ & Translation)
    {
      pose.translation = x.segment<3>(at) * translationScale_;
      at += 3;
    }
    if (blocks_ & Angle)
    {
      pose.angle = x(at++);
    }
    if (blocks_ & Deformation)
    {
      pose.deformation = x.segment(at, grid_->parameterCount());
      at += grid_->parameterCount();
    }
  }
  if (blocks_ & Global)
  {
    global = x.segment(at, global_->parameterCount());
  }
}

LandmarkMatrix CorrespondenceObjective::landmarks(const std::vector<SubjectPose>& poses,
                                                  const Eigen::VectorXd& global) const
{
  const GlobalSamples at = globalSamples(landmarks_, global_, global);
  const int ns = static_cast<int>(subjects_.size());
  LandmarkMatrix X(3 * landmarks_.count(), ns);
  parallelFor(ns, settings_.threads,
              [&](int i)
              {
                const SubjectSamples s = subjectSamples(subjects_[i], poses[i], grid_, at, false);
                const Eigen::Matrix3d R = rotationOfQuaternion(poses[i].quaternion);
                for (int k = 0; k < landmarks_.count(); ++k)
                {
                  X.block<3, 1>(3 * k, i) = R * s.centred.row(k).transpose() + poses[i].translation;
                }
              });
  return X;
}

double CorrespondenceObjective::descriptionLength(const std::vector<SubjectPose>& poses,
                                                  const Eigen::VectorXd& global) const
{
  return shape::descriptionLength(landmarks(poses, global), settings_.cutoff).value;
}

double CorrespondenceObjective::minimumDeterminant(const std::vector<SubjectPose>& poses) const
{
  if (!grid_)
  {
    return 1.0;
  }
  const int ns = static_cast<int>(poses.size());
  std::vector<double> smallest(ns, 1.0);
  parallelFor(ns, settings_.threads,
              [&](int i) { smallest[i] = deformationDeterminant(*grid_, poses[i], check_); });
  return *std::min_element(smallest.begin(), smallest.end());
}

double CorrespondenceObjective::operator()(const Eigen::VectorXd& x, Eigen::VectorXd& gradient)
{
  const double infinity = std::numeric_limits<double>::infinity();
  gradient.setZero(x.size());
  std::vector<SubjectPose> poses;
  Eigen::VectorXd global;
  unpack(x, poses, global);
  const int ns = static_cast<int>(subjects_.size());
  const int np = landmarks_.count();
  if ((blocks_ & Global) && global_->minimumJacobianDeterminant(
                                global_->expand(global), check_.around, check_.along) < barrier_)
  {
    return infinity;
  }
  Workspace& w = *work_;
  globalSamples(landmarks_, global_, global, w.at);
  const GlobalSamples& at = w.at;
  w.samples.resize(ns);
  std::vector<SubjectSamples>& samples = w.samples;
  std::vector<char> folded(ns, 0);
  w.X.resize(3 * np, ns);
  LandmarkMatrix& X = w.X;
  parallelFor(ns, settings_.threads,
              [&](int i)
              {
                if ((blocks_ & Deformation) &&
                    deformationDeterminant(*grid_, poses[i], check_) < barrier_)
                {
                  folded[i] = 1;
                  return;
                }
                subjectSamples(subjects_[i], poses[i], grid_, at, true, samples[i]);
                const Eigen::Matrix3d R = rotationOfQuaternion(poses[i].quaternion);
                for (int k = 0; k < np; ++k)
                {
                  X.block<3, 1>(3 * k, i) =
                      R * samples[i].centred.row(k).transpose() + poses[i].translation;
                }
              });
  for (char f : folded)
  {
    if (f)
    {
      return infinity;
    }
  }
  Eigen::MatrixXd& G = w.G;
  const DescriptionLength dl = shape::descriptionLength(X, settings_.cutoff, &G, &w.dl);
  double value = dl.value;
  const double penaltyWeight = settings_.rotationPenalty / ns;
  const double deformationWeight = settings_.deformationWeight / ns;
  std::vector<double> penalties(ns, 0.0);
  std::vector<Eigen::Matrix<double, Eigen::Dynamic, 2>> globalGradients(ns);
  parallelFor(
      ns, settings_.threads,
      [&](int i)
      {
        const SubjectPose& pose = poses[i];
        const SubjectSamples& s = samples[i];
        const Eigen::Matrix3d R = rotationOfQuaternion(pose.quaternion);
        Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
        Eigen::Vector3d gt = Eigen::Vector3d::Zero();
        double gAngle = 0.0;
        Eigen::VectorXd gDeformation;
        if (blocks_ & Deformation)
        {
          gDeformation = Eigen::VectorXd::Zero(grid_->parameterCount());
        }
        if (blocks_ & Global)
        {
          globalGradients[i].setZero(np, 2);
        }
        for (int k = 0; k < np; ++k)
        {
          const Eigen::Vector3d g = G.block<3, 1>(3 * k, i);
          S += g * s.centred.row(k);
          gt += g;
          const Eigen::Vector3d h = R.transpose() * g;
          const Eigen::Vector2d gv(h.dot(s.dAngle.row(k)), h.dot(s.dAxial.row(k)));
          gAngle += gv(0);
          if (blocks_ & Deformation)
          {
            grid_->addParameterGradient(at.value(k, 0), at.value(k, 1), gv, gDeformation);
          }
          if (blocks_ & Global)
          {
            globalGradients[i].row(k) = (s.jacobian[k].transpose() * gv).transpose();
          }
        }
        int offset = i * perSubject_;
        if (blocks_ & Rotation)
        {
          const auto dR = rotationDerivatives(pose.quaternion);
          const double norm = pose.quaternion.norm();
          penalties[i] = penaltyWeight * (1.0 - norm) * (1.0 - norm);
          for (int m = 0; m < 4; ++m)
          {
            gradient(offset + m) = (dR[m].array() * S.array()).sum() +
                                   penaltyWeight * 2.0 * (norm - 1.0) * pose.quaternion(m) / norm;
          }
          offset += 4;
        }
        if (blocks_ & Translation)
        {
          gradient.segment<3>(offset) = gt * translationScale_;
          offset += 3;
        }
        if (blocks_ & Angle)
        {
          gradient(offset++) = gAngle;
        }
        if (blocks_ & Deformation)
        {
          Eigen::VectorXd gEta;
          penalties[i] += deformationWeight * grid_->dirichletEnergy(pose.deformation, &gEta);
          gradient.segment(offset, gDeformation.size()) = gDeformation + deformationWeight * gEta;
        }
      });
  for (double p : penalties)
  {
    value += p;
  }
  if (blocks_ & Global)
  {
    Eigen::VectorXd gGlobal = Eigen::VectorXd::Zero(global_->parameterCount());
    for (int k = 0; k < np; ++k)
    {
      Eigen::Vector2d sum = Eigen::Vector2d::Zero();
      for (int i = 0; i < ns; ++i)
      {
        sum += globalGradients[i].row(k).transpose();
      }
      global_->addParameterGradient(landmarks_.parameters(k, 0), landmarks_.parameters(k, 1), sum,
                                    gGlobal);
    }
    gradient.tail(gGlobal.size()) = gGlobal;
  }
  return value;
}

UniformityObjective::UniformityObjective(const std::vector<CorrespondenceSubject>& subjects,
                                         const LandmarkGrid& landmarks,
                                         const ReparameterizationGrid* grid,
                                         const ReparameterizationGrid& global,
                                         const std::vector<SubjectPose>& poses,
                                         const CorrespondenceSettings& settings)
    : subjects_(subjects), landmarks_(landmarks), grid_(grid), global_(global), poses_(poses),
      weight_(settings.uniformityWeight), threads_(settings.threads),
      check_(foldCheckGrid(settings, landmarks.length)),
      minimumDeterminant_(settings.minimumDeterminant)
{
}

double UniformityObjective::operator()(const Eigen::VectorXd& x, Eigen::VectorXd& gradient)
{
  const double infinity = std::numeric_limits<double>::infinity();
  gradient.setZero(x.size());
  const int np = landmarks_.count();
  const int ns = static_cast<int>(subjects_.size());
  if (global_.minimumJacobianDeterminant(global_.expand(x), check_.around, check_.along) <
      minimumDeterminant_)
  {
    return infinity;
  }
  const GlobalSamples at = globalSamples(landmarks_, &global_, x);
  std::vector<Eigen::Matrix<double, Eigen::Dynamic, 3>> points(ns);
  std::vector<std::vector<Eigen::Matrix<double, 3, 2>>> derivatives(ns);
  parallelFor(ns, threads_,
              [&](int i)
              {
                const SubjectSamples s = subjectSamples(subjects_[i], poses_[i], grid_, at, true);
                const Eigen::Matrix3d R = rotationOfQuaternion(poses_[i].quaternion);
                points[i].resize(np, 3);
                derivatives[i].resize(np);
                for (int k = 0; k < np; ++k)
                {
                  points[i].row(k) =
                      (R * s.centred.row(k).transpose() + poses_[i].translation).transpose();
                  Eigen::Matrix<double, 3, 2> dx;
                  dx.col(0) = R * s.dAngle.row(k).transpose();
                  dx.col(1) = R * s.dAxial.row(k).transpose();
                  derivatives[i][k] = dx * s.jacobian[k];
                }
              });
  Eigen::Matrix<double, Eigen::Dynamic, 3> mean =
      Eigen::Matrix<double, Eigen::Dynamic, 3>::Zero(np, 3);
  for (int i = 0; i < ns; ++i)
  {
    mean += points[i];
  }
  mean /= ns;
  Eigen::Matrix<double, Eigen::Dynamic, 3> gMean;
  double value = gridStretch(landmarks_, mean, &gMean);
  if (!std::isfinite(value))
  {
    return infinity;
  }
  for (int k = 0; k < np; ++k)
  {
    Eigen::Matrix<double, 3, 2> dMean = Eigen::Matrix<double, 3, 2>::Zero();
    for (int i = 0; i < ns; ++i)
    {
      dMean += derivatives[i][k];
    }
    dMean /= ns;
    const Eigen::Vector2d gu = dMean.transpose() * gMean.row(k).transpose();
    global_.addParameterGradient(landmarks_.parameters(k, 0), landmarks_.parameters(k, 1), gu,
                                 gradient);
  }
  Eigen::VectorXd gEta;
  value += weight_ * global_.dirichletEnergy(x, &gEta);
  gradient += weight_ * gEta;
  return value;
}

double UniformityObjective::meanStretch(const Eigen::VectorXd& x) const
{
  const int np = landmarks_.count();
  const int ns = static_cast<int>(subjects_.size());
  const GlobalSamples at = globalSamples(landmarks_, &global_, x);
  Eigen::Matrix<double, Eigen::Dynamic, 3> mean =
      Eigen::Matrix<double, Eigen::Dynamic, 3>::Zero(np, 3);
  for (int i = 0; i < ns; ++i)
  {
    const SubjectSamples s = subjectSamples(subjects_[i], poses_[i], grid_, at, false);
    const Eigen::Matrix3d R = rotationOfQuaternion(poses_[i].quaternion);
    for (int k = 0; k < np; ++k)
    {
      mean.row(k) += (R * s.centred.row(k).transpose() + poses_[i].translation).transpose();
    }
  }
  mean /= ns;
  return gridStretch(landmarks_, mean);
}

std::optional<ReparameterizationGrid> stateGrid(const CorrespondenceState& state, double length)
{
  if (state.level < 1)
  {
    return std::nullopt;
  }
  return ReparameterizationGrid::forLevel(state.level, length);
}

std::vector<CorrespondenceSubject>
subjectsAsUsed(const std::vector<CorrespondenceSubject>& subjects, const CorrespondenceState& state)
{
  std::vector<CorrespondenceSubject> out = subjects;
  for (size_t i = 0; i < out.size(); ++i)
  {
    if (state.isReversed(static_cast<int>(i)))
    {
      out[i].surface = reversedSurface(out[i].surface);
    }
  }
  return out;
}

Eigen::Matrix<double, Eigen::Dynamic, 2> subjectParameters(const CorrespondenceState& state,
                                                           int subject, const LandmarkGrid& grid)
{
  const auto reparameterization = stateGrid(state, grid.length);
  const ReparameterizationGrid* g = reparameterization ? &*reparameterization : nullptr;
  const GlobalSamples at = globalSamples(grid, g, state.global);
  const SubjectPose& pose = state.poses.at(subject);
  Displacement d;
  const bool deformed = g && pose.deformation.size() == g->parameterCount();
  if (deformed)
  {
    d = g->expand(pose.deformation);
  }
  const bool reversed = state.isReversed(subject);
  Eigen::Matrix<double, Eigen::Dynamic, 2> out(grid.count(), 2);
  for (int k = 0; k < grid.count(); ++k)
  {
    Eigen::Vector2d v = at.value.row(k).transpose();
    if (deformed)
    {
      v = g->map(d, v(0), v(1)).value;
    }
    const double angle = v(0) + pose.angle;
    const double axial = std::clamp(v(1), 0.0, grid.length);
    // The reversed surface at (a, z) is the given one at (-a, h - z).
    out(k, 0) = wrapAngle(reversed ? -angle : angle);
    out(k, 1) = reversed ? grid.length - axial : axial;
  }
  return out;
}

SubjectPoseObjective::SubjectPoseObjective(
    const LandmarkMatrix& population, int subject, const CorrespondenceSubject& surface,
    const LandmarkGrid& landmarks, const CorrespondenceSettings& settings, double translationScale,
    const ReparameterizationGrid* grid, const ReparameterizationGrid* global,
    const Eigen::VectorXd& globalParameters)
    : population_(population), subject_(subject), surface_(surface), landmarks_(landmarks),
      settings_(settings), scale_(translationScale), grid_(grid),
      check_(foldCheckGrid(settings, landmarks.length)), barrier_(settings.minimumDeterminant)
{
  const Eigen::Index ns = population.cols();
  if (ns < 3 || subject < 0 || subject >= ns || population.rows() != 3 * landmarks.count())
  {
    throw InvalidInputError("the pose of one subject needs a population of at least 3 subjects "
                            "on the same landmarks");
  }
  at_ = globalSamples(landmarks, global, globalParameters).value;
  offset_ = (population.rowwise().sum() - population.col(subject)) / static_cast<double>(ns - 1);
  centred_ = population.colwise() - offset_;
  gram_ = centred_.transpose() * centred_;
}

int SubjectPoseObjective::parameterCount() const
{
  return 8 + (grid_ ? grid_->parameterCount() : 0);
}

Eigen::VectorXd SubjectPoseObjective::pack(const SubjectPose& pose) const
{
  Eigen::VectorXd x = Eigen::VectorXd::Zero(parameterCount());
  x.head<4>() = pose.quaternion;
  x.segment<3>(4) = pose.translation / scale_;
  x(7) = pose.angle;
  if (grid_ && pose.deformation.size() == grid_->parameterCount())
  {
    x.tail(grid_->parameterCount()) = pose.deformation;
  }
  return x;
}

SubjectPose SubjectPoseObjective::unpack(const Eigen::VectorXd& x) const
{
  SubjectPose pose;
  pose.quaternion = x.head<4>();
  pose.translation = x.segment<3>(4) * scale_;
  pose.angle = x(7);
  if (grid_)
  {
    pose.deformation = x.tail(grid_->parameterCount());
  }
  return pose;
}

Eigen::VectorXd SubjectPoseObjective::landmarks(const SubjectPose& pose) const
{
  GlobalSamples at;
  at.value = at_;
  const SubjectSamples s = subjectSamples(surface_, pose, grid_, at, false);
  const Eigen::Matrix3d R = rotationOfQuaternion(pose.quaternion);
  Eigen::VectorXd y(3 * landmarks_.count());
  for (int k = 0; k < landmarks_.count(); ++k)
  {
    y.segment<3>(3 * k) = R * s.centred.row(k).transpose() + pose.translation;
  }
  return y;
}

double SubjectPoseObjective::operator()(const Eigen::VectorXd& x, Eigen::VectorXd& gradient)
{
  const double infinity = std::numeric_limits<double>::infinity();
  gradient.setZero(parameterCount());
  const SubjectPose pose = unpack(x);
  if (grid_ && deformationDeterminant(*grid_, pose, check_) < barrier_)
  {
    return infinity;
  }
  const int np = landmarks_.count();
  const int ns = static_cast<int>(population_.cols());
  GlobalSamples at;
  at.value = at_;
  const SubjectSamples s = subjectSamples(surface_, pose, grid_, at, true);
  const Eigen::Matrix3d R = rotationOfQuaternion(pose.quaternion);
  Eigen::VectorXd y(3 * np);
  for (int k = 0; k < np; ++k)
  {
    y.segment<3>(3 * k) = R * s.centred.row(k).transpose() + pose.translation;
  }
  if (!y.allFinite())
  {
    return infinity;
  }
  const Eigen::VectorXd z = y - offset_;
  centred_.col(subject_) = z;
  const Eigen::VectorXd products = centred_.transpose() * z;
  gram_.col(subject_) = products;
  gram_.row(subject_) = products.transpose();
  Eigen::MatrixXd M;
  const DescriptionLength dl = descriptionLengthOfGram(gram_, np, settings_.cutoff, &M);
  // d mu / d y = X M e_i; the offset drops out because M = H (...) and 1^T H = 0.
  const Eigen::VectorXd g = centred_ * M.col(subject_);
  const double norm = pose.quaternion.norm();
  const double penaltyWeight = settings_.rotationPenalty / ns;
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  Eigen::Vector3d gt = Eigen::Vector3d::Zero();
  double gAngle = 0.0;
  Eigen::VectorXd gDeformation;
  if (grid_)
  {
    gDeformation = Eigen::VectorXd::Zero(grid_->parameterCount());
  }
  for (int k = 0; k < np; ++k)
  {
    const Eigen::Vector3d gk = g.segment<3>(3 * k);
    S += gk * s.centred.row(k);
    gt += gk;
    const Eigen::Vector3d h = R.transpose() * gk;
    const Eigen::Vector2d gv(h.dot(s.dAngle.row(k)), h.dot(s.dAxial.row(k)));
    gAngle += gv(0);
    if (grid_)
    {
      grid_->addParameterGradient(at_(k, 0), at_(k, 1), gv, gDeformation);
    }
  }
  const auto dR = rotationDerivatives(pose.quaternion);
  for (int m = 0; m < 4; ++m)
  {
    gradient(m) = (dR[m].array() * S.array()).sum() +
                  penaltyWeight * 2.0 * (norm - 1.0) * pose.quaternion(m) / norm;
  }
  gradient.segment<3>(4) = gt * scale_;
  gradient(7) = gAngle;
  double value = dl.value + penaltyWeight * (1.0 - norm) * (1.0 - norm);
  if (grid_)
  {
    const double weight = settings_.deformationWeight / ns;
    Eigen::VectorXd gEta;
    value += weight * grid_->dirichletEnergy(pose.deformation, &gEta);
    gradient.tail(gDeformation.size()) = gDeformation + weight * gEta;
  }
  return value;
}

} // namespace tubular::shape
