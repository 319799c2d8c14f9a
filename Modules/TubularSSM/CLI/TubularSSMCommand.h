#pragma once

#include "CLI/CommandProgress.h"

#include <iosfwd>

/// The TubularSSM command (the Slicer CLI and `tubular ssm build`): returns the exit code, 0
/// when every subject was modelled, 1 when some were skipped, 2 or more when no model was
/// written.
int runTubularSSMCommand(int argc, const char* const* argv, tubular::cli::OutputStyle style,
                         std::ostream& out, std::ostream& err);
