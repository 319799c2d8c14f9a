#include "Statistics/GroupTests.h"

#include "Core/Errors.h"
#include "Core/Parallel.h"
#include "Core/Random.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

namespace tubular::stats
{

namespace
{

// x^T A^+ x for a singular (or nearly singular) symmetric A, from its eigen decomposition: in
// the directions where A has no variance, a non-zero x is infinitely unlikely (+infinity: the
// groups differ where neither varies), a zero x no evidence at all.
double quadraticWithPseudoInverse(const Eigen::Matrix3d& A, const Eigen::Vector3d& x, double empty)
{
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen;
  eigen.computeDirect(A);
  const double largest = std::max(0.0, eigen.eigenvalues().maxCoeff());
  const double tolerance = std::max(1e-10 * largest, empty);
  // A difference counts where A has no variance when it is more than rounding: 1e-9 mm, or a
  // millionth of the standard deviation in the other directions.
  const double negligible = 1e-9 + 1e-6 * std::sqrt(largest);
  double q = 0.0;
  for (int k = 0; k < 3; ++k)
  {
    const double along = eigen.eigenvectors().col(k).dot(x);
    if (eigen.eigenvalues()(k) > tolerance && eigen.eigenvalues()(k) > 0.0)
    {
      q += along * along / eigen.eigenvalues()(k);
    }
    else if (std::abs(along) > negligible)
    {
      return std::numeric_limits<double>::infinity();
    }
  }
  return q;
}

// x^T A^-1 x for a symmetric 3 x 3 A given by its six entries (xx, xy, xz, yy, yz, zz); where A
// is singular, or has a direction of variance below `empty` (the rounding of second moments
// computed from sums: a tiny fraction of the landmark's own variation),
// quadraticWithPseudoInverse().
double quadraticWithInverse(double a, double b, double c, double d, double e, double f,
                            const double x[3], double empty)
{
  // A = [a b c; b d e; c e f]; adjugate / det.
  const double A00 = d * f - e * e, A01 = c * e - b * f, A02 = b * e - c * d;
  const double A11 = a * f - c * c, A12 = b * c - a * e, A22 = a * d - b * b;
  const double det = a * A00 + b * A01 + c * A02;
  const double scale = std::max({std::abs(a), std::abs(d), std::abs(f), 1e-300});
  // det / scale^2 bounds the smallest eigenvalue from below (up to a factor 3).
  if (!(det > 1e-14 * scale * scale * scale) || det < 3.0 * empty * scale * scale)
  {
    Eigen::Matrix3d A;
    A << a, b, c, b, d, e, c, e, f;
    return quadraticWithPseudoInverse(A, Eigen::Vector3d(x[0], x[1], x[2]), empty);
  }
  const double q = x[0] * (A00 * x[0] + A01 * x[1] + A02 * x[2]) +
                   x[1] * (A01 * x[0] + A11 * x[1] + A12 * x[2]) +
                   x[2] * (A02 * x[0] + A12 * x[1] + A22 * x[2]);
  return q / det;
}

void checkSubjects(const std::vector<LandmarkSet>& subjects, const char* what)
{
  if (subjects.empty())
  {
    throw InvalidInputError(std::string(what) + ": no subjects");
  }
  for (const LandmarkSet& s : subjects)
  {
    if (s.rows() != subjects.front().rows())
    {
      throw InvalidInputError(std::string(what) + ": the subjects have different landmark counts");
    }
  }
}

// The unpaired data: per landmark, centred on the pooled mean, the coordinates and their
// products. D(i, 9k + c): x, y, z, xx, xy, xz, yy, yz, zz.
Eigen::MatrixXd unpairedData(const std::vector<LandmarkSet>& subjects)
{
  const int ns = static_cast<int>(subjects.size());
  const Eigen::Index np = subjects.front().rows();
  LandmarkSet mean = LandmarkSet::Zero(np, 3);
  for (const LandmarkSet& s : subjects)
  {
    mean += s / ns;
  }
  Eigen::MatrixXd D(ns, 9 * np);
  for (int i = 0; i < ns; ++i)
  {
    for (Eigen::Index k = 0; k < np; ++k)
    {
      const double x = subjects[i](k, 0) - mean(k, 0), y = subjects[i](k, 1) - mean(k, 1),
                   z = subjects[i](k, 2) - mean(k, 2);
      D(i, 9 * k + 0) = x;
      D(i, 9 * k + 1) = y;
      D(i, 9 * k + 2) = z;
      D(i, 9 * k + 3) = x * x;
      D(i, 9 * k + 4) = x * y;
      D(i, 9 * k + 5) = x * z;
      D(i, 9 * k + 6) = y * y;
      D(i, 9 * k + 7) = y * z;
      D(i, 9 * k + 8) = z * z;
    }
  }
  return D;
}

// T² of Eq. 5.19 from the group sums of one landmark.
double unpairedStatistic(const double* sx, const double* total, double nx, double ny)
{
  double mx[3], my[3], d[3];
  for (int c = 0; c < 3; ++c)
  {
    mx[c] = sx[c] / nx;
    my[c] = (total[c] - sx[c]) / ny;
    d[c] = mx[c] - my[c];
  }
  // Second moments -> covariances; M = Cx / nx + Cy / ny.
  const int pairs[6][2] = {{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}};
  double M[6];
  for (int e = 0; e < 6; ++e)
  {
    const int a = pairs[e][0], b = pairs[e][1];
    const double sxx = sx[3 + e], syy = total[3 + e] - sx[3 + e];
    const double cx = (sxx - nx * mx[a] * mx[b]) / (nx - 1.0);
    const double cy = (syy - ny * my[a] * my[b]) / (ny - 1.0);
    M[e] = cx / nx + cy / ny;
  }
  // The landmark's variance about the pooled mean (the data are centred on it).
  const double spread = (total[3] + total[6] + total[8]) / (nx + ny);
  return quadraticWithInverse(M[0], M[1], M[2], M[3], M[4], M[5], d, 1e-12 * spread);
}

// T² of Eq. 5.24 from the signed sum of the differences and their (sign-free) second moments.
double pairedStatistic(const double* sum, const double* second, double n)
{
  double zbar[3];
  for (int c = 0; c < 3; ++c)
  {
    zbar[c] = sum[c] / n;
  }
  const int pairs[6][2] = {{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}};
  double C[6];
  for (int e = 0; e < 6; ++e)
  {
    C[e] = (second[e] - n * zbar[pairs[e][0]] * zbar[pairs[e][1]]) / (n - 1.0);
  }
  const double spread = (second[0] + second[3] + second[5]) / n;
  return n * quadraticWithInverse(C[0], C[1], C[2], C[3], C[4], C[5], zbar, 1e-12 * spread);
}

// Runs `labellings` rows (made by `fill`, one row per labelling, block by block) through
// `statistic`, and counts per landmark the labellings whose statistic reaches the reference's.
// Row 0 of the first block is the reference labelling.
struct Counter
{
  Eigen::VectorXd reference;
  std::vector<long long> reached;
};

template <class Fill, class Statistic>
Counter countReaching(int labellings, int width, Eigen::Index landmarks, int columnsPerLandmark,
                      const Eigen::MatrixXd& data, const PermutationSettings& settings,
                      const Fill& fill, const Statistic& statistic)
{
  Counter counter;
  counter.reference = Eigen::VectorXd::Zero(landmarks);
  counter.reached.assign(landmarks, 0);
  constexpr int kBlock = 256;
  const int blocks = (labellings + kBlock - 1) / kBlock;
  const int threads = threadCount(settings.threads, 64);
  const Eigen::Index chunk =
      std::max<Eigen::Index>(1, (landmarks + 4 * threads - 1) / (4 * threads));
  const int chunks = static_cast<int>((landmarks + chunk - 1) / chunk);
  Eigen::MatrixXd B(kBlock, width);
  for (int block = 0; block < blocks; ++block)
  {
    if (settings.keepGoing && !settings.keepGoing())
    {
      throw CancelledError("the group test was cancelled");
    }
    const int first = block * kBlock, rows = std::min(kBlock, labellings - first);
    for (int r = 0; r < rows; ++r)
    {
      fill(first + r, B, r);
    }
    parallelFor(chunks, threads,
                [&](int c)
                {
                  const Eigen::Index k0 = c * chunk, k1 = std::min(landmarks, k0 + chunk);
                  const Eigen::MatrixXd sums =
                      B.topRows(rows) *
                      data.middleCols(columnsPerLandmark * k0, columnsPerLandmark * (k1 - k0));
                  for (Eigen::Index k = k0; k < k1; ++k)
                  {
                    for (int r = 0; r < rows; ++r)
                    {
                      const double t = statistic(sums, r, k, k - k0);
                      if (block == 0 && r == 0)
                      {
                        counter.reference(k) = t;
                      }
                      // Ties count as reaching (numerically equal labellings included).
                      const double ref = counter.reference(k);
                      if (t >= ref ||
                          (std::isfinite(ref) && t >= ref - 1e-10 * std::max(1.0, std::abs(ref))))
                      {
                        ++counter.reached[k];
                      }
                    }
                  }
                });
    if (settings.progress)
    {
      settings.progress(static_cast<double>(block + 1) / blocks,
                        "permutations: " + std::to_string(std::min(labellings, first + rows)) +
                            " of " + std::to_string(labellings));
    }
  }
  return counter;
}

} // namespace

double binomial(int n, int k, double cap)
{
  if (k < 0 || k > n)
  {
    return 0.0;
  }
  k = std::min(k, n - k);
  double value = 1.0;
  for (int i = 1; i <= k; ++i)
  {
    value = value * (n - k + i) / i;
    if (value > cap)
    {
      return value;
    }
  }
  return std::round(value);
}

Eigen::VectorXd hotellingUnpaired(const std::vector<LandmarkSet>& subjects,
                                  const std::vector<char>& inX)
{
  PermutationSettings one;
  one.permutations = 0;
  one.threads = 1;
  // The reference alone: one labelling through the same code as the permutations.
  checkSubjects(subjects, "Hotelling T2");
  const int ns = static_cast<int>(subjects.size());
  if (static_cast<int>(inX.size()) != ns)
  {
    throw InvalidInputError("Hotelling T2: one label per subject is needed");
  }
  const int nx = static_cast<int>(std::count(inX.begin(), inX.end(), 1));
  if (nx < 2 || ns - nx < 2 || ns < 5)
  {
    throw InvalidInputError("the unpaired Hotelling T2 needs at least 2 subjects in each group "
                            "and 5 in all (groups of " +
                            std::to_string(nx) + " and " + std::to_string(ns - nx) + ")");
  }
  const Eigen::MatrixXd D = unpairedData(subjects);
  const Eigen::RowVectorXd total = D.colwise().sum();
  const Counter c = countReaching(
      1, ns, subjects.front().rows(), 9, D, one,
      [&](int, Eigen::MatrixXd& B, int r)
      {
        for (int i = 0; i < ns; ++i)
        {
          B(r, i) = inX[i] ? 1.0 : 0.0;
        }
      },
      [&](const Eigen::MatrixXd& sums, int r, Eigen::Index k, Eigen::Index local)
      {
        Eigen::Matrix<double, 1, 9> s = sums.block<1, 9>(r, 9 * local);
        return unpairedStatistic(s.data(), &total(9 * k), nx, ns - nx);
      });
  return c.reference;
}

Eigen::VectorXd hotellingPaired(const std::vector<LandmarkSet>& differences,
                                const std::vector<int>& signs)
{
  checkSubjects(differences, "paired Hotelling T2");
  const int n = static_cast<int>(differences.size());
  if (n < 4 || static_cast<int>(signs.size()) != n)
  {
    throw InvalidInputError("the paired Hotelling T2 needs at least 4 pairs (" + std::to_string(n) +
                            " given)");
  }
  const Eigen::Index np = differences.front().rows();
  Eigen::VectorXd t(np);
  for (Eigen::Index k = 0; k < np; ++k)
  {
    double sum[3] = {0, 0, 0}, second[6] = {0, 0, 0, 0, 0, 0};
    for (int i = 0; i < n; ++i)
    {
      const Eigen::RowVector3d z = differences[i].row(k);
      for (int c = 0; c < 3; ++c)
      {
        sum[c] += signs[i] * z(c);
      }
      second[0] += z(0) * z(0);
      second[1] += z(0) * z(1);
      second[2] += z(0) * z(2);
      second[3] += z(1) * z(1);
      second[4] += z(1) * z(2);
      second[5] += z(2) * z(2);
    }
    t(k) = pairedStatistic(sum, second, n);
  }
  return t;
}

GroupTest unpairedTest(const std::vector<LandmarkSet>& subjects, const std::vector<char>& inX,
                       const PermutationSettings& settings)
{
  GroupTest test;
  test.statistic = hotellingUnpaired(subjects, inX); // checks the groups
  const int ns = static_cast<int>(subjects.size());
  const int nx = static_cast<int>(std::count(inX.begin(), inX.end(), 1));
  const double distinct = binomial(ns, nx, 1e12);
  test.exact = distinct <= settings.permutations;
  // Exact: every labelling once (the reference among them); else the reference then m random
  // permutations of the labels.
  std::vector<std::vector<char>> enumerated;
  if (test.exact)
  {
    std::vector<char> pick(ns, 0);
    std::fill(pick.begin(), pick.begin() + nx, 1);
    std::sort(pick.begin(), pick.end()); // the first combination in lexicographic order
    do
    {
      enumerated.push_back(pick);
    } while (std::next_permutation(pick.begin(), pick.end()));
  }
  const int labellings = test.exact ? static_cast<int>(enumerated.size()) : settings.permutations;
  Random random(settings.seed);
  std::vector<char> shuffled = inX;
  const Eigen::MatrixXd D = unpairedData(subjects);
  const Eigen::RowVectorXd total = D.colwise().sum();
  const Counter c = countReaching(
      labellings + 1, ns, subjects.front().rows(), 9, D, settings,
      [&](int index, Eigen::MatrixXd& B, int r)
      {
        const std::vector<char>* labels = &inX;
        if (index > 0 && test.exact)
        {
          labels = &enumerated[index - 1];
        }
        else if (index > 0)
        {
          for (int i = ns - 1; i > 0; --i) // Fisher-Yates
          {
            const int j = static_cast<int>(random.next() % static_cast<std::uint64_t>(i + 1));
            std::swap(shuffled[i], shuffled[j]);
          }
          labels = &shuffled;
        }
        for (int i = 0; i < ns; ++i)
        {
          B(r, i) = (*labels)[i] ? 1.0 : 0.0;
        }
      },
      [&](const Eigen::MatrixXd& sums, int r, Eigen::Index k, Eigen::Index local)
      {
        Eigen::Matrix<double, 1, 9> s = sums.block<1, 9>(r, 9 * local);
        return unpairedStatistic(s.data(), &total(9 * k), nx, ns - nx);
      });
  test.labellings = labellings;
  test.p.resize(test.statistic.size());
  for (Eigen::Index k = 0; k < test.p.size(); ++k)
  {
    // The reference row counts itself once: exact p = #{t >= t_ref} / L over the L labellings;
    // random p = (1 + #{t_i >= t_ref}) / (m + 1).
    const double reached = static_cast<double>(c.reached[k]);
    test.p(k) = test.exact ? (reached - 1.0) / labellings : reached / (labellings + 1.0);
  }
  return test;
}

GroupTest pairedTest(const std::vector<LandmarkSet>& x, const std::vector<LandmarkSet>& y,
                     const PermutationSettings& settings)
{
  if (x.size() != y.size())
  {
    throw InvalidInputError("the paired test needs as many subjects in each group");
  }
  std::vector<LandmarkSet> z(x.size());
  for (size_t i = 0; i < x.size(); ++i)
  {
    if (x[i].rows() != y[i].rows())
    {
      throw InvalidInputError("the paired test: a pair with different landmark counts");
    }
    z[i] = x[i] - y[i];
  }
  const int n = static_cast<int>(z.size());
  GroupTest test;
  test.statistic = hotellingPaired(z, std::vector<int>(n, 1)); // checks n >= 4
  // A global sign flip leaves T² unchanged: 2^(n-1) distinct labellings (the first pair fixed).
  const double distinct = n - 1 < 62 ? std::ldexp(1.0, n - 1) : 1e18;
  test.exact = distinct <= settings.permutations;
  const int labellings = test.exact ? static_cast<int>(distinct) : settings.permutations;
  const Eigen::Index np = z.front().rows();
  Eigen::MatrixXd Z(n, 3 * np);
  Eigen::MatrixXd second = Eigen::MatrixXd::Zero(1, 6 * np);
  for (int i = 0; i < n; ++i)
  {
    for (Eigen::Index k = 0; k < np; ++k)
    {
      const Eigen::RowVector3d v = z[i].row(k);
      Z.block<1, 3>(i, 3 * k) = v;
      second(0, 6 * k + 0) += v(0) * v(0);
      second(0, 6 * k + 1) += v(0) * v(1);
      second(0, 6 * k + 2) += v(0) * v(2);
      second(0, 6 * k + 3) += v(1) * v(1);
      second(0, 6 * k + 4) += v(1) * v(2);
      second(0, 6 * k + 5) += v(2) * v(2);
    }
  }
  Random random(settings.seed);
  const Counter c = countReaching(
      labellings + 1, n, np, 3, Z, settings,
      [&](int index, Eigen::MatrixXd& B, int r)
      {
        for (int i = 0; i < n; ++i)
        {
          if (index == 0)
          {
            B(r, i) = 1.0;
          }
          else if (test.exact)
          {
            // Labelling index - 1 in binary, pair 0 never swapped.
            B(r, i) = i == 0 ? 1.0 : (((index - 1) >> (i - 1)) & 1 ? -1.0 : 1.0);
          }
          else
          {
            B(r, i) = random.next() >> 63 ? -1.0 : 1.0;
          }
        }
      },
      [&](const Eigen::MatrixXd& sums, int r, Eigen::Index k, Eigen::Index local)
      {
        const double s[3] = {sums(r, 3 * local), sums(r, 3 * local + 1), sums(r, 3 * local + 2)};
        return pairedStatistic(s, &second(0, 6 * k), n);
      });
  test.labellings = labellings;
  test.p.resize(np);
  for (Eigen::Index k = 0; k < np; ++k)
  {
    const double reached = static_cast<double>(c.reached[k]);
    test.p(k) = test.exact ? (reached - 1.0) / labellings : reached / (labellings + 1.0);
  }
  return test;
}

FalseDiscoveryRate benjaminiHochberg(const Eigen::VectorXd& p, double alpha)
{
  const Eigen::Index n = p.size();
  FalseDiscoveryRate r;
  r.significant.assign(n, 0);
  r.q = Eigen::VectorXd::Ones(n);
  if (n == 0)
  {
    return r;
  }
  std::vector<Eigen::Index> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](Eigen::Index a, Eigen::Index b) { return p(a) < p(b); });
  // i_FDR = max{i : p_(i) <= alpha i / n} (1-based); 0: no discovery.
  Eigen::Index last = 0;
  for (Eigen::Index i = 1; i <= n; ++i)
  {
    if (p(order[i - 1]) <= alpha * static_cast<double>(i) / static_cast<double>(n))
    {
      last = i;
    }
  }
  if (last > 0)
  {
    r.threshold = p(order[last - 1]);
    for (Eigen::Index k = 0; k < n; ++k)
    {
      if (p(k) <= r.threshold) // ties of p_(i_FDR) included
      {
        r.significant[k] = 1;
        ++r.discoveries;
      }
    }
  }
  // q_(i) = min_{j >= i} n p_(j) / j, capped at 1.
  double running = 1.0;
  for (Eigen::Index i = n; i >= 1; --i)
  {
    running = std::min(running, static_cast<double>(n) * p(order[i - 1]) / static_cast<double>(i));
    r.q(order[i - 1]) = std::min(1.0, running);
  }
  return r;
}

CovariateTest covariateTest(const std::vector<LandmarkSet>& subjects, const Eigen::VectorXd& x,
                            const PermutationSettings& settings)
{
  const int ns = static_cast<int>(subjects.size());
  if (ns < 5 || x.size() != ns)
  {
    throw InvalidInputError("a covariate test needs at least 5 subjects with a value (there are " +
                            std::to_string(std::min<Eigen::Index>(ns, x.size())) + ")");
  }
  if (!x.allFinite())
  {
    throw InvalidInputError("a covariate test needs finite covariate values");
  }
  const Eigen::VectorXd xc = x.array() - x.mean();
  const double sxx = xc.squaredNorm();
  if (!(sxx > 1e-300) || xc.cwiseAbs().maxCoeff() <= 1e-12 * std::max(1.0, x.cwiseAbs().maxCoeff()))
  {
    throw InvalidInputError("the covariate has one value for every subject: nothing to regress on");
  }
  const Eigen::Index np = subjects.front().rows();
  // D(i, 3k + c): subject i's coordinate c of landmark k about the landmark's mean.
  Eigen::MatrixXd D(ns, 3 * np);
  for (int i = 0; i < ns; ++i)
  {
    if (subjects[i].rows() != np)
    {
      throw InvalidInputError("the subjects of a covariate test have different landmark counts");
    }
    for (Eigen::Index k = 0; k < np; ++k)
    {
      D.block<1, 3>(i, 3 * k) = subjects[i].row(k);
    }
  }
  D.rowwise() -= D.colwise().mean();
  Eigen::VectorXd syy(np);
  for (Eigen::Index k = 0; k < np; ++k)
  {
    syy(k) = D.middleCols(3 * k, 3).squaredNorm();
  }
  const auto rSquared = [&](const Eigen::VectorXd& v, Eigen::Index k)
  {
    const double explained = v.segment<3>(3 * k).squaredNorm() / sxx;
    return syy(k) > 0.0 ? std::min(1.0, explained / syy(k)) : 0.0;
  };
  CovariateTest test;
  const Eigen::VectorXd reference = D.transpose() * xc;
  test.slope.resize(np, 3);
  test.rSquared.resize(np);
  for (Eigen::Index k = 0; k < np; ++k)
  {
    test.slope.row(k) = reference.segment<3>(3 * k).transpose() / sxx;
    test.rSquared(k) = rSquared(reference, k);
  }
  // Permutations in blocks: the explained sums of a block are one matrix product.
  test.permutations = std::max(1, settings.permutations);
  std::vector<long long> reached(np, 0);
  Random random(settings.seed);
  Eigen::VectorXd shuffled = xc;
  constexpr int kBlock = 64;
  for (int done = 0; done < test.permutations; done += kBlock)
  {
    if (settings.keepGoing && !settings.keepGoing())
    {
      throw CancelledError("the covariate test was cancelled");
    }
    if (settings.progress)
    {
      settings.progress(static_cast<double>(done) / test.permutations, "covariate permutations");
    }
    const int b = std::min(kBlock, test.permutations - done);
    Eigen::MatrixXd X(ns, b);
    for (int c = 0; c < b; ++c)
    {
      for (int i = ns - 1; i > 0; --i) // Fisher-Yates
      {
        const int j = static_cast<int>(random.next() % static_cast<std::uint64_t>(i + 1));
        std::swap(shuffled(i), shuffled(j));
      }
      X.col(c) = shuffled;
    }
    const Eigen::MatrixXd V = D.transpose() * X;
    for (int c = 0; c < b; ++c)
    {
      for (Eigen::Index k = 0; k < np; ++k)
      {
        // A tie counts as reaching (with a relative tolerance for the rounding of the sums).
        reached[k] += rSquared(V.col(c), k) >= test.rSquared(k) * (1.0 - 1e-12) ? 1 : 0;
      }
    }
  }
  test.p.resize(np);
  for (Eigen::Index k = 0; k < np; ++k)
  {
    test.p(k) = (1.0 + reached[k]) / (test.permutations + 1.0);
  }
  return test;
}

} // namespace tubular::stats
