#pragma once

// Populations written as files and the readers of TubularSSM's outputs, for the module's tests.

#include "IO/MeshConversion.h"
#include "IO/MeshIO.h"
#include "Mesh/TriangleMesh.h"
#include "Phantoms/SweptTube.h"
#include "Scene/ArrayNames.h"

#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <Eigen/Geometry>

#include <filesystem>
#include <fstream>
#include <numeric>
#include <string>
#include <unistd.h>

namespace tubular::test
{

inline std::string freshFolder(const std::string& name)
{
  namespace fs = std::filesystem;
  const fs::path path =
      fs::temp_directory_path() / ("tubularssm-" + std::to_string(::getpid()) + "-" + name);
  fs::remove_all(path);
  fs::create_directories(path);
  return path.string();
}

/// A bent tube with an elliptic section that tapers from one end to the other (so that no
/// rotation maps it onto itself), `around` x `along` vertices, in RAS.
inline TriangleMesh taperedEllipticTube(int around = 40, int along = 40, double length = 80.0)
{
  phantoms::SweepSpec spec;
  spec.around = around;
  spec.along = along;
  spec.centre = [length](double s)
  {
    // Not planar: the tube is chiral, so its mirror image is no rotated copy of it.
    return Eigen::Vector3d(0.12 * length * std::sin(M_PI * s) + 0.05 * length * s * s,
                           0.08 * length * s * s * s, length * s);
  };
  spec.radius = [](double theta, double s)
  {
    const double a = 7.0 * (1.0 + 0.3 * s), b = 4.5 * (1.0 + 0.1 * s);
    return a * b / std::hypot(b * std::cos(theta), a * std::sin(theta));
  };
  return phantoms::sweepTube(spec);
}

/// The mesh moved rigidly, its vertices renumbered and its faces reordered (seeded).
inline TriangleMesh movedAndRenumbered(const TriangleMesh& mesh, const Eigen::Matrix3d& R,
                                       const Eigen::Vector3d& t, unsigned seed)
{
  const int n = mesh.vertexCount();
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::uint64_t state = seed * 2654435761u + 1;
  for (int i = n - 1; i > 0; --i)
  {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    std::swap(order[i], order[static_cast<int>((state >> 33) % (i + 1))]);
  }
  std::vector<int> newIndex(n);
  TriangleMesh out;
  out.V.resize(n, 3);
  for (int i = 0; i < n; ++i)
  {
    newIndex[order[i]] = i;
    out.V.row(i) = (R * mesh.V.row(order[i]).transpose() + t).transpose();
  }
  out.F.resize(mesh.faceCount(), 3);
  for (int f = 0; f < mesh.faceCount(); ++f)
  {
    const int g = static_cast<int>((f + 37ull * seed) %
                                   static_cast<unsigned>(mesh.faceCount())); // faces reordered
    out.F.row(g) << newIndex[mesh.F(f, 0)], newIndex[mesh.F(f, 1)], newIndex[mesh.F(f, 2)];
  }
  return out;
}

inline TriangleMesh mirroredMesh(const TriangleMesh& mesh)
{
  TriangleMesh out = mesh;
  out.V.col(0) = -out.V.col(0);
  out.F.col(1).swap(out.F.col(2));
  return out;
}

/// The landmarks of a corresponded subject (in its file's coordinates, LPS) and its
/// SubjectToModel matrix.
struct Corresponded
{
  Eigen::Matrix<double, Eigen::Dynamic, 3> points; // in the model frame, RAS
  Eigen::Matrix<double, Eigen::Dynamic, 3> input;  // in the subject's input coordinates, RAS
};

inline Corresponded readCorresponded(const std::string& path)
{
  vtkSmartPointer<vtkPolyData> poly = readSurface(path);
  Corresponded c;
  const int n = static_cast<int>(poly->GetNumberOfPoints());
  c.input.resize(n, 3);
  for (int k = 0; k < n; ++k)
  {
    double p[3];
    poly->GetPoint(k, p);
    c.input.row(k) << p[0], p[1], p[2];
  }
  vtkDataArray* m = poly->GetFieldData()->GetArray(arrays::SubjectToModel);
  Eigen::Matrix4d lps = Eigen::Matrix4d::Identity();
  if (m && m->GetNumberOfComponents() == 16)
  {
    for (int r = 0; r < 4; ++r)
    {
      for (int col = 0; col < 4; ++col)
      {
        lps(r, col) = m->GetComponent(0, 4 * r + col);
      }
    }
  }
  // The matrix maps file (LPS) coordinates; the points were read into RAS.
  const Eigen::Matrix4d flip = Eigen::Vector4d(-1, -1, 1, 1).asDiagonal();
  const Eigen::Matrix4d ras = flip * lps * flip;
  c.points.resize(n, 3);
  for (int k = 0; k < n; ++k)
  {
    c.points.row(k) =
        (ras.topLeftCorner<3, 3>() * c.input.row(k).transpose() + ras.topRightCorner<3, 1>())
            .transpose();
  }
  return c;
}

inline void writeText(const std::string& path, const std::string& text)
{
  std::ofstream(path) << text;
}

} // namespace tubular::test
