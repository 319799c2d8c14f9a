#pragma once

#include "CLI/CommandProgress.h"

#include <iosfwd>

/// Runs TubularSegment with command-line arguments described by TubularSegment.xml (argv[0] is
/// the program name). Returns 0 on success, 1 when the input is refused or the work fails, 2 for
/// a bad command line.
int runSegmentCommand(int argc, const char* const* argv, tubular::cli::OutputStyle style,
                      std::ostream& out, std::ostream& err);
