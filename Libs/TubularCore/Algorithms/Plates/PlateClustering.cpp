#include "Plates/PlateClustering.h"

#include "Core/Errors.h"
#include "Core/Random.h"

#include <Eigen/LU>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>

namespace tubular::plates
{

namespace
{

void checkPopulation(const std::vector<Patch>& patches, const char* what)
{
  if (patches.empty())
  {
    throw InvalidInputError(std::string(what) + ": no regions of contact");
  }
  for (const Patch& p : patches)
  {
    if (p.rows() != patches.front().rows())
    {
      throw InvalidInputError(std::string(what) +
                              ": the regions of contact have different landmark counts");
    }
  }
}

Patch meanPatch(const std::vector<Patch>& patches)
{
  Patch mean = Patch::Zero(patches.front().rows(), 3);
  for (const Patch& p : patches)
  {
    mean += p;
  }
  return mean / static_cast<double>(patches.size());
}

double meanSquaredDistance(const Patch& a, const Patch& b)
{
  return (a - b).squaredNorm() / static_cast<double>(a.rows());
}

} // namespace

std::vector<Patch> alignPatches(const std::vector<Patch>& patches, const Patch& frame,
                                int maxIterations, double tolerance)
{
  checkPopulation(patches, "aligning the regions of contact");
  std::vector<Patch> aligned = patches;
  // Start from the frame (the ROC on the mean surface), then iterate against the mean.
  Patch mean = frame;
  for (int iteration = 0; iteration < maxIterations; ++iteration)
  {
    for (size_t i = 0; i < aligned.size(); ++i)
    {
      aligned[i] = procrustes(patches[i], mean).apply(patches[i]);
    }
    Patch next = meanPatch(aligned);
    // The mean of rigidly aligned patches may drift as a whole: pin it to the frame.
    next = procrustes(next, frame).apply(next);
    const double change = meanSquaredDistance(next, mean);
    mean = next;
    if (change <= tolerance * std::max(1.0, mean.squaredNorm() / mean.rows()))
    {
      break;
    }
  }
  for (size_t i = 0; i < aligned.size(); ++i)
  {
    aligned[i] = procrustes(patches[i], mean).apply(patches[i]);
  }
  return aligned;
}

double quantileDistance(std::vector<double> distances, double q)
{
  if (distances.empty())
  {
    throw InvalidInputError("a quantile of no distances");
  }
  if (!(q > 0.0 && q <= 100.0))
  {
    throw InvalidInputError("a quantile must lie in (0, 100]");
  }
  const size_t n = distances.size();
  // k = ceil(q n / 100), computed so that q n / 100 landing on an integer is not rounded up.
  size_t k = static_cast<size_t>(std::ceil(q * static_cast<double>(n) / 100.0 - 1e-9));
  k = std::clamp<size_t>(k, 1, n);
  std::nth_element(distances.begin(), distances.begin() + (k - 1), distances.end());
  return distances[k - 1];
}

std::vector<double> fitDistances(const Patch& roc, const Patch& plate)
{
  const Patch moved = procrustes(roc, plate).apply(roc);
  std::vector<double> d(roc.rows());
  for (Eigen::Index v = 0; v < roc.rows(); ++v)
  {
    d[v] = (moved.row(v) - plate.row(v)).norm();
  }
  return d;
}

SubjectFit subjectFit(const Patch& roc, const Patch& plate)
{
  const std::vector<double> d = fitDistances(roc, plate);
  SubjectFit fit;
  fit.e50 = quantileDistance(d, 50.0);
  fit.e90 = quantileDistance(d, 90.0);
  fit.e100 = quantileDistance(d, 100.0);
  const double n = static_cast<double>(d.size());
  fit.within1mm = std::count_if(d.begin(), d.end(), [](double x) { return x <= 1.0; }) / n;
  fit.within2mm = std::count_if(d.begin(), d.end(), [](double x) { return x <= 2.0; }) / n;
  return fit;
}

Clustering lloyd(const std::vector<Patch>& aligned, std::vector<Patch> centres, int maxIterations)
{
  const int ns = static_cast<int>(aligned.size()), k = static_cast<int>(centres.size());
  Clustering c;
  c.plates = k;
  c.cluster.assign(ns, -1);
  std::vector<double> distance(ns);
  for (int iteration = 0; iteration <= maxIterations; ++iteration)
  {
    bool changed = false;
    for (int i = 0; i < ns; ++i)
    {
      int best = 0;
      double bestDistance = std::numeric_limits<double>::infinity();
      for (int j = 0; j < k; ++j)
      {
        const double d = meanSquaredDistance(aligned[i], centres[j]);
        if (d < bestDistance) // ties go to the lower index: deterministic
        {
          best = j;
          bestDistance = d;
        }
      }
      distance[i] = bestDistance;
      changed = changed || best != c.cluster[i];
      c.cluster[i] = best;
    }
    // An empty cluster takes the subject farthest from its centre (never the last of another).
    std::vector<int> sizes(k, 0);
    for (int i = 0; i < ns; ++i)
    {
      ++sizes[c.cluster[i]];
    }
    for (int j = 0; j < k; ++j)
    {
      if (sizes[j] > 0)
      {
        continue;
      }
      int farthest = -1;
      for (int i = 0; i < ns; ++i)
      {
        if (sizes[c.cluster[i]] > 1 && (farthest < 0 || distance[i] > distance[farthest]))
        {
          farthest = i;
        }
      }
      if (farthest < 0)
      {
        break; // fewer subjects than clusters: cannot happen for k <= n_s
      }
      --sizes[c.cluster[farthest]];
      c.cluster[farthest] = j;
      sizes[j] = 1;
      distance[farthest] = 0.0;
      changed = true;
    }
    if (!changed && iteration > 0)
    {
      break;
    }
    for (int j = 0; j < k; ++j)
    {
      centres[j].setZero();
    }
    for (int i = 0; i < ns; ++i)
    {
      centres[c.cluster[i]] += aligned[i];
    }
    for (int j = 0; j < k; ++j)
    {
      centres[j] /= static_cast<double>(std::max(1, sizes[j]));
    }
  }
  c.objective = 0.0;
  for (int i = 0; i < ns; ++i)
  {
    c.objective += meanSquaredDistance(aligned[i], centres[c.cluster[i]]);
  }
  c.objective /= ns;
  c.centres = std::move(centres);
  return c;
}

namespace
{

// One more centre by k-means++ (D^2 sampling) given the chosen ones.
Patch seedCentre(const std::vector<Patch>& aligned, const std::vector<Patch>& chosen,
                 Random& random)
{
  const int ns = static_cast<int>(aligned.size());
  if (chosen.empty())
  {
    return aligned[static_cast<int>(random.uniform() * ns) % ns];
  }
  std::vector<double> weight(ns);
  double total = 0.0;
  for (int i = 0; i < ns; ++i)
  {
    double nearest = std::numeric_limits<double>::infinity();
    for (const Patch& c : chosen)
    {
      nearest = std::min(nearest, meanSquaredDistance(aligned[i], c));
    }
    weight[i] = nearest;
    total += nearest;
  }
  if (!(total > 0.0))
  {
    return aligned[static_cast<int>(random.uniform() * ns) % ns]; // every subject is a centre
  }
  double pick = random.uniform() * total;
  for (int i = 0; i < ns; ++i)
  {
    pick -= weight[i];
    if (pick < 0.0 && weight[i] > 0.0)
    {
      return aligned[i];
    }
  }
  for (int i = ns - 1; i >= 0; --i)
  {
    if (weight[i] > 0.0)
    {
      return aligned[i];
    }
  }
  return aligned.back();
}

void addErrors(const std::vector<Patch>& aligned, Clustering& c)
{
  c.fits.resize(aligned.size());
  c.e50 = c.e90 = c.e100 = 0.0;
  for (size_t i = 0; i < aligned.size(); ++i)
  {
    c.fits[i] = subjectFit(aligned[i], c.centres[c.cluster[i]]);
    c.e50 += c.fits[i].e50;
    c.e90 += c.fits[i].e90;
    c.e100 += c.fits[i].e100;
  }
  const double ns = static_cast<double>(aligned.size());
  c.e50 /= ns;
  c.e90 /= ns;
  c.e100 /= ns;
}

// Renumbers the clusters by their first subject, so that equal partitions read equally.
void canonicalOrder(Clustering& c)
{
  std::map<int, int> rename;
  for (int label : c.cluster)
  {
    rename.emplace(label, static_cast<int>(rename.size()));
  }
  std::vector<Patch> centres(c.centres.size());
  for (const auto& [from, to] : rename)
  {
    centres[to] = c.centres[from];
  }
  for (int& label : c.cluster)
  {
    label = rename.at(label);
  }
  c.centres = std::move(centres);
}

} // namespace

std::vector<Clustering> clusterPatches(const std::vector<Patch>& aligned,
                                       const ClusteringSettings& settings)
{
  checkPopulation(aligned, "clustering the regions of contact");
  const int ns = static_cast<int>(aligned.size());
  const int maxPlates = std::min(std::max(1, settings.maxPlates), ns);
  Random random(settings.seed);
  std::vector<Clustering> results;
  for (int k = 1; k <= maxPlates; ++k)
  {
    if (settings.keepGoing && !settings.keepGoing())
    {
      throw CancelledError("the plate design was cancelled");
    }
    if (settings.progress)
    {
      settings.progress(static_cast<double>(k - 1) / maxPlates,
                        "clustering: " + std::to_string(k) + " plates");
    }
    Clustering best;
    best.objective = std::numeric_limits<double>::infinity();
    const auto consider = [&](Clustering candidate)
    {
      if (candidate.objective < best.objective)
      {
        best = std::move(candidate);
      }
    };
    if (k == 1)
    {
      consider(lloyd(aligned, {meanPatch(aligned)}, settings.maxIterations));
    }
    else
    {
      // Warm start: the previous centres plus one k-means++ centre.
      std::vector<Patch> warm = results.back().centres;
      warm.push_back(seedCentre(aligned, warm, random));
      consider(lloyd(aligned, warm, settings.maxIterations));
      for (int r = 0; r < settings.restarts; ++r)
      {
        std::vector<Patch> seeds;
        while (static_cast<int>(seeds.size()) < k)
        {
          seeds.push_back(seedCentre(aligned, seeds, random));
        }
        consider(lloyd(aligned, seeds, settings.maxIterations));
      }
    }
    canonicalOrder(best);
    addErrors(aligned, best);
    results.push_back(std::move(best));
  }
  if (settings.progress)
  {
    settings.progress(1.0, "clustering: done");
  }
  return results;
}

std::vector<LeaveOneOutFit> leaveOneOutFits(const std::vector<Patch>& aligned,
                                            const std::vector<Clustering>& designs)
{
  checkPopulation(aligned, "the leave-one-out fit of the plates");
  const int ns = static_cast<int>(aligned.size());
  if (ns < 2)
  {
    throw InvalidInputError("the leave-one-out fit of the plates needs at least 2 subjects");
  }
  std::vector<LeaveOneOutFit> rows;
  for (const Clustering& design : designs)
  {
    if (design.plates >= ns || static_cast<int>(design.cluster.size()) != ns)
    {
      continue;
    }
    LeaveOneOutFit row;
    row.plates = design.plates;
    std::vector<int> members(design.centres.size(), 0);
    for (int c : design.cluster)
    {
      ++members[c];
    }
    for (int i = 0; i < ns; ++i)
    {
      const int own = design.cluster[i];
      double best = std::numeric_limits<double>::infinity();
      Patch nearestCentre;
      for (std::size_t c = 0; c < design.centres.size(); ++c)
      {
        Patch centre = design.centres[c];
        if (static_cast<int>(c) == own)
        {
          if (members[c] <= 1)
          {
            continue; // the subject's own plate does not exist without it
          }
          centre = (members[c] * centre - aligned[i]) / (members[c] - 1.0);
        }
        const double d = (aligned[i] - centre).squaredNorm();
        if (d < best)
        {
          best = d;
          nearestCentre = centre;
        }
      }
      const SubjectFit fit = subjectFit(aligned[i], nearestCentre);
      row.e50 += fit.e50 / ns;
      row.e90 += fit.e90 / ns;
      row.e100 += fit.e100 / ns;
    }
    rows.push_back(row);
  }
  return rows;
}

double adjustedRandIndex(const std::vector<int>& a, const std::vector<int>& b)
{
  if (a.size() != b.size() || a.empty())
  {
    throw InvalidInputError("adjusted Rand index: labellings of different sizes");
  }
  std::map<std::pair<int, int>, double> joint;
  std::map<int, double> rows, cols;
  for (size_t i = 0; i < a.size(); ++i)
  {
    joint[{a[i], b[i]}] += 1.0;
    rows[a[i]] += 1.0;
    cols[b[i]] += 1.0;
  }
  const auto pairs = [](double n) { return n * (n - 1.0) / 2.0; };
  double index = 0.0, sumRows = 0.0, sumCols = 0.0;
  for (const auto& [key, n] : joint)
  {
    index += pairs(n);
  }
  for (const auto& [key, n] : rows)
  {
    sumRows += pairs(n);
  }
  for (const auto& [key, n] : cols)
  {
    sumCols += pairs(n);
  }
  const double expected = sumRows * sumCols / pairs(static_cast<double>(a.size()));
  const double maximum = 0.5 * (sumRows + sumCols);
  if (maximum == expected)
  {
    return 1.0; // both labellings trivial (one cluster, or all singletons)
  }
  return (index - expected) / (maximum - expected);
}

} // namespace tubular::plates
