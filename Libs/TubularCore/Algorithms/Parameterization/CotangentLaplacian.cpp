#include "Parameterization/CotangentLaplacian.h"

#include <Eigen/Geometry>

namespace tubular
{

CornerWeights halfCotangents(const TriangleMesh& mesh)
{
  CornerWeights w(mesh.faceCount(), 3);
  for (int f = 0; f < mesh.faceCount(); ++f)
  {
    for (int k = 0; k < 3; ++k)
    {
      const Eigen::Vector3d o = mesh.V.row(mesh.F(f, k));
      const Eigen::Vector3d a = mesh.V.row(mesh.F(f, (k + 1) % 3)).transpose() - o;
      const Eigen::Vector3d b = mesh.V.row(mesh.F(f, (k + 2) % 3)).transpose() - o;
      w(f, k) = 0.5 * a.dot(b) / a.cross(b).norm();
    }
  }
  return w;
}

Eigen::SparseMatrix<double> cotangentStiffness(const TriangleMesh& mesh, const MeshConnectivity& c,
                                               const CornerWeights& weights)
{
  const int n = mesh.vertexCount();
  std::vector<double> edgeWeight(c.edgeCount(), 0.0);
  for (int f = 0; f < mesh.faceCount(); ++f)
  {
    for (int k = 0; k < 3; ++k)
    {
      // faceEdges[f][k] joins corners k and k+1; its opposite corner is k+2.
      edgeWeight[c.faceEdges[f][k]] += weights(f, (k + 2) % 3);
    }
  }
  // Edges are sorted by (low, high) vertex, which is exactly the column-major order of the
  // strictly lower triangle; each column starts with its diagonal entry.
  Eigen::SparseMatrix<double> L(n, n);
  L.resizeNonZeros(n + c.edgeCount());
  int* outer = L.outerIndexPtr();
  int* inner = L.innerIndexPtr();
  double* values = L.valuePtr();
  Eigen::VectorXd diagonal = Eigen::VectorXd::Zero(n);
  for (int e = 0; e < c.edgeCount(); ++e)
  {
    diagonal[c.edges[e][0]] += edgeWeight[e];
    diagonal[c.edges[e][1]] += edgeWeight[e];
  }
  int position = 0;
  int e = 0;
  for (int column = 0; column < n; ++column)
  {
    outer[column] = position;
    inner[position] = column;
    values[position++] = diagonal[column];
    for (; e < c.edgeCount() && c.edges[e][0] == column; ++e)
    {
      inner[position] = c.edges[e][1];
      values[position++] = -edgeWeight[e];
    }
  }
  outer[n] = position;
  return L;
}

double symmetricProduct(const Eigen::SparseMatrix<double>& lower, const Eigen::VectorXd& x,
                        const Eigen::VectorXd& y)
{
  double total = 0.0;
  for (int column = 0; column < lower.outerSize(); ++column)
  {
    for (Eigen::SparseMatrix<double>::InnerIterator it(lower, column); it; ++it)
    {
      const int row = static_cast<int>(it.row());
      if (row == column)
      {
        total += it.value() * x[row] * y[row];
      }
      else
      {
        total += it.value() * (x[row] * y[column] + x[column] * y[row]);
      }
    }
  }
  return total;
}

Eigen::VectorXd periodicRightHandSide(const TriangleMesh& mesh, const CornerWeights& weights,
                                      const Faces& offsets, double period)
{
  Eigen::VectorXd b = Eigen::VectorXd::Zero(mesh.vertexCount());
  for (int f = 0; f < mesh.faceCount(); ++f)
  {
    for (int k = 0; k < 3; ++k)
    {
      const int i = (k + 1) % 3, j = (k + 2) % 3; // the edge opposite corner k
      const int jump = offsets(f, i) - offsets(f, j);
      if (jump != 0)
      {
        // d/du_i of w/2 (u_i - u_j + period*jump)^2 moves -w*period*jump to the right side.
        const double value = weights(f, k) * period * jump;
        b[mesh.F(f, i)] -= value;
        b[mesh.F(f, j)] += value;
      }
    }
  }
  return b;
}

} // namespace tubular
