#pragma once

#include <functional>
#include <string>

namespace tubular
{

/// Runs `draw` (which renders a picture and writes it) in a child process, so that a renderer
/// that aborts the process (VTK does when the X server goes away during a run) takes only that
/// picture with it, never the results the caller has computed. Returns "" when the child
/// succeeded, else why not: the message it threw, or the signal that stopped it.
std::string drawInChildProcess(const std::function<void()>& draw);

} // namespace tubular
