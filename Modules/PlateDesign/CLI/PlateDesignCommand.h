#pragma once

#include "CLI/CommandProgress.h"

#include <iosfwd>

/// The PlateDesign command (the Slicer CLI and `tubular plates`): returns the exit code, 0 when
/// the plates were written, 1 when the input was refused or the run failed (nothing written).
int runPlateDesignCommand(int argc, const char* const* argv, tubular::cli::OutputStyle style,
                          std::ostream& out, std::ostream& err);
