#pragma once

#include <iosfwd>
#include <string>

/// Runs the demonstration on built-in phantoms and writes models, figures, a summary and an
/// index.html into `folder`. Returns the process exit code.
int runDemo(const std::string& folder, std::ostream& out, std::ostream& err);
