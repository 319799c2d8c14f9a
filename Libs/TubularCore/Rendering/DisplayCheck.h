#pragma once

#include <string>

namespace tubular
{

/// Why this process cannot render now, or "" when it can. VTK renders only through X here,
/// and aborts the process when it cannot reach a display: so every renderer asks this first.
/// Checks that DISPLAY is set, that the X server answers and that it offers OpenGL (GLX).
std::string renderingUnavailableReason();

/// The last line of a refusal to render: what is missing and how to run `commandLine` under a
/// virtual display.
std::string renderingHint(const std::string& reason, const std::string& commandLine);

/// Throws InvalidInputError with renderingHint() for this process' own command line when
/// rendering is unavailable.
void requireRendering();

/// The command line this process was started with, quoted for a shell.
std::string currentCommandLine();

} // namespace tubular
