#include "Phantoms/DefectPhantoms.h"

#include "Parameterization/CylindricalMap.h"
#include "Phantoms/TubePhantoms.h"

#include <cmath>
#include <vector>

namespace tubular::phantoms
{

TriangleMesh withoutOneRing(const TriangleMesh& mesh, int v)
{
  std::vector<int> rows;
  for (int f = 0; f < mesh.faceCount(); ++f)
  {
    if (mesh.F(f, 0) != v && mesh.F(f, 1) != v && mesh.F(f, 2) != v)
    {
      rows.push_back(f);
    }
  }
  TriangleMesh result;
  result.V = mesh.V;
  result.F.resize(static_cast<Eigen::Index>(rows.size()), 3);
  for (size_t i = 0; i < rows.size(); ++i)
  {
    result.F.row(static_cast<Eigen::Index>(i)) = mesh.F.row(rows[i]);
  }
  return result;
}

TriangleMesh cylinderWithSideHole()
{
  const int around = 16, along = 12;
  const TriangleMesh cylinder = openCylinder(1.0, 4.0, around, along);
  return withoutOneRing(cylinder, (along / 2) * around + 3);
}

TriangleMesh torus(double major, double minor, int around, int along)
{
  TriangleMesh mesh;
  mesh.V.resize(static_cast<Eigen::Index>(around) * along, 3);
  for (int j = 0; j < along; ++j)
  {
    const double phi = kTwoPi * j / along;
    for (int i = 0; i < around; ++i)
    {
      const double theta = kTwoPi * i / around;
      const double r = major + minor * std::cos(theta);
      mesh.V.row(j * around + i) << r * std::cos(phi), r * std::sin(phi), minor * std::sin(theta);
    }
  }
  mesh.F.resize(static_cast<Eigen::Index>(2) * around * along, 3);
  int f = 0;
  for (int j = 0; j < along; ++j)
  {
    for (int i = 0; i < around; ++i)
    {
      const int a = j * around + i, b = j * around + (i + 1) % around;
      const int c = ((j + 1) % along) * around + (i + 1) % around,
                d = ((j + 1) % along) * around + i;
      mesh.F.row(f++) << a, d, c;
      mesh.F.row(f++) << a, c, b;
    }
  }
  return mesh;
}

TriangleMesh torusWithTwoHoles()
{
  const int around = 24, along = 48;
  return withoutOneRing(withoutOneRing(torus(3.0, 1.0, around, along), 0), (along / 2) * around);
}

TriangleMesh cylinderWithFin()
{
  TriangleMesh mesh = openCylinder(1.0, 4.0, 16, 12);
  const int a = mesh.F(100, 0), b = mesh.F(100, 1);
  TriangleMesh fin;
  fin.V.resize(mesh.vertexCount() + 1, 3);
  fin.V.topRows(mesh.vertexCount()) = mesh.V;
  fin.V.row(mesh.vertexCount()) = 0.5 * (mesh.V.row(a) + mesh.V.row(b)) * 2.0;
  fin.F.resize(mesh.faceCount() + 1, 3);
  fin.F.topRows(mesh.faceCount()) = mesh.F;
  fin.F.row(mesh.faceCount()) << a, b, mesh.vertexCount();
  return fin;
}

TriangleMesh twoCylinders()
{
  const TriangleMesh one = openCylinder(1.0, 4.0, 16, 12);
  TriangleMesh both;
  both.V.resize(2 * one.vertexCount(), 3);
  both.V.topRows(one.vertexCount()) = one.V;
  both.V.bottomRows(one.vertexCount()) = one.V;
  both.V.bottomRows(one.vertexCount()).col(0).array() += 5.0;
  both.F.resize(2 * one.faceCount(), 3);
  both.F.topRows(one.faceCount()) = one.F;
  both.F.bottomRows(one.faceCount()) = one.F.array() + one.vertexCount();
  return both;
}

} // namespace tubular::phantoms
