#pragma once

#include "CLI/CommandProgress.h"

#include <iosfwd>

/// The TubularSSMAnalysis command (the Slicer CLI and `tubular ssm analyze`): 0 when the report
/// was written, 1 when the input was refused or the run failed (nothing written).
int runTubularSSMAnalysisCommand(int argc, const char* const* argv, tubular::cli::OutputStyle style,
                                 std::ostream& out, std::ostream& err);
