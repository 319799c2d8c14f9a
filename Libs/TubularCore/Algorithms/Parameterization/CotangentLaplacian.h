#pragma once

#include "Mesh/MeshConnectivity.h"
#include "Mesh/TriangleMesh.h"

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace tubular
{

/// #F by 3 half cotangents: entry (f, k) is cot(angle at corner k) / 2, the weight face f gives
/// to its edge opposite corner k, i.e. the edge between corners k+1 and k+2.
using CornerWeights = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
CornerWeights halfCotangents(const TriangleMesh& mesh);

/// The cotangent stiffness matrix L (#V by #V, lower triangle stored, column-major) with
/// L_ij = -w_ij and L_ii = sum_j w_ij, w_ij the sum of the half cotangents opposite edge ij
/// (Eq. 2.6). The Dirichlet energy of a function u is u^T L u / 2 (Eq. 2.5), and its
/// pattern is the diagonal plus one entry per edge.
Eigen::SparseMatrix<double> cotangentStiffness(const TriangleMesh& mesh, const MeshConnectivity& c,
                                               const CornerWeights& weights);

/// x^T L y for a stiffness matrix stored as its lower triangle.
double symmetricProduct(const Eigen::SparseMatrix<double>& lower, const Eigen::VectorXd& x,
                        const Eigen::VectorXd& y);

/// Right-hand side that the jumps of a periodic function add to L u = b: inside face f the
/// function's value at corner k is u[F(f,k)] + period * offsets(f,k) (Eq. 2.4, derived from the
/// energy rather than the printed Eq. 2.10). Returns the #V vector b.
Eigen::VectorXd periodicRightHandSide(const TriangleMesh& mesh, const CornerWeights& weights,
                                      const Faces& offsets, double period);

} // namespace tubular
