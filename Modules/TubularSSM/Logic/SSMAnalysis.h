#pragma once

// The analysis of a TubularSSM model (the TubularSSMAnalysis command): model quality, the shape
// space (mean +- 3 SD of the first modes, the subjects' coefficients, the landmark covariance)
// and group differences per landmark (Hotelling T², permutations, FDR), written as a report
// folder a researcher reads.

#include "Core/Progress.h"
#include "Statistics/GroupTests.h"
#include "Statistics/ModelQuality.h"

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace tubular::ssm
{

struct AnalysisSettings
{
  std::string subjectTable;   // "": the groups and pairs stored in the model
  std::string groupA, groupB; // "": the two groups there are, or every pair of groups
  std::string test =
      "auto"; // auto (paired when the two groups are complete pairs) | unpaired | paired
  int permutations = 10000;
  double alpha = 0.05;
  std::uint64_t seed = 1;
  int maxModes = 0;   // quality for m = 1 .. (0: the modes holding 99 % of the variance)
  int samples = 200;  // n_t of the specificity
  int shapeModes = 3; // mean +- 3 SD files and pictures of the first modes
  bool quality = true;
  bool pictures = true;
  int threads = 0;
  std::string covariate; // a numeric column of the subject table ("": none)
  ProgressCallback progress;
  std::function<bool()> keepGoing;
};

struct Comparison
{
  std::string a, b;
  bool paired = false;
  int na = 0, nb = 0; // subjects (pairs: both the pair count)
  stats::GroupTest test;
  stats::FalseDiscoveryRate fdr;
  std::string file; // groups-<A>-vs-<B>.vtp
  /// Why this test: asked for, or what the pair column gave when --test auto chose.
  std::string testReason;
  /// Subjects of the two groups the test did not use (a paired test uses complete pairs only).
  std::vector<std::string> leftOut;
};

struct CovariateRegression
{
  std::string name;
  int subjects = 0;
  std::vector<std::string> leftOut; // no value, or not a number
  stats::CovariateTest test;
  stats::FalseDiscoveryRate fdr;
  std::string file; // covariate-<name>.vtp
};

struct AnalysisResult
{
  std::optional<CovariateRegression> covariate;
  std::vector<stats::QualityRow> quality;
  std::vector<Comparison> comparisons;
  int subjects = 0;
  std::string report;
  /// Pictures that could not be drawn, and why (the rest of the report is written).
  std::vector<std::string> warnings;
};

/// The 1 SD ellipsoid of landmark k as a tensor (the square root of its covariance), from the
/// n_p x 9 matrix of the landmarks' covariances (row k: the 3 x 3 covariance, column-major).
Eigen::Matrix3d covarianceGlyph(const Eigen::MatrixXd& covariances, int k);

/// Checks the model folder, the table, the groups and the output folder (new, empty or written
/// by this command) first, then analyzes and writes the report folder through a temporary
/// folder renamed at the end. Throws InvalidInputError naming the input.
AnalysisResult analyzeModel(const std::string& modelFolder, const AnalysisSettings& settings,
                            const std::string& outputFolder, const std::string& commandLine = "");

} // namespace tubular::ssm
