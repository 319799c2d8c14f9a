#pragma once

#include <iosfwd>

/// How a CylParam run talks to its caller.
enum class CylParamOutputStyle
{
  /// Slicer's CLI protocol on stdout (<filter-progress> tags), messages on stderr.
  Slicer,
  /// A progress line per stage on stderr and the report on stdout, for people at a shell.
  Shell,
};

/// Runs CylParam with command-line arguments described by CylParam.xml (argv[0] is the
/// program name). Returns the process exit code: 0 on success, 1 when the input is refused or
/// the work fails, 2 for a bad command line.
int runCylParamCommand(int argc, const char* const* argv, CylParamOutputStyle style,
                       std::ostream& out, std::ostream& err);
