#pragma once

#include "CLI/CommandProgress.h"

#include <iosfwd>

/// Runs ColonRegistration with command-line arguments described by ColonRegistration.xml (argv[0]
/// is the program name). Returns the exit code: 0 on success, 1 when the input is refused or
/// the work fails, 2 for a bad command line.
int runColonRegistrationCommand(int argc, const char* const* argv, tubular::cli::OutputStyle style,
                                std::ostream& out, std::ostream& err);
