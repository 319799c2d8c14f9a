#include "Rendering/DisplayCheck.h"

#include "Core/Errors.h"

#include <GL/glx.h>
#include <X11/Xlib.h>

#include <cstdlib>
#include <fstream>
#include <mutex>

namespace tubular
{

namespace
{

std::string probeDisplay()
{
  const char* name = std::getenv("DISPLAY");
  if (!name || !*name)
  {
    return "no X display (DISPLAY is not set)";
  }
  // Xlib calls the I/O error handler, which exits, only after a connection existed; opening
  // one reports failure by returning null.
  Display* display = XOpenDisplay(nullptr);
  if (!display)
  {
    return std::string("the X display '") + name + "' cannot be opened";
  }
  int errorBase = 0, eventBase = 0;
  const bool glx = glXQueryExtension(display, &errorBase, &eventBase);
  XCloseDisplay(display);
  if (!glx)
  {
    return std::string("the X display '") + name + "' offers no OpenGL (GLX)";
  }
  return "";
}

} // namespace

std::string renderingUnavailableReason()
{
  // The answer does not change while the process runs; ask the server once.
  static std::once_flag once;
  static std::string reason;
  std::call_once(once, [] { reason = probeDisplay(); });
  return reason;
}

std::string renderingHint(const std::string& reason, const std::string& commandLine)
{
  return "rendering needs an X display with OpenGL and " + reason +
         "; run it under a virtual display: xvfb-run -a " + commandLine;
}

void requireRendering()
{
  const std::string reason = renderingUnavailableReason();
  if (!reason.empty())
  {
    throw InvalidInputError(renderingHint(reason, currentCommandLine()));
  }
}

std::string currentCommandLine()
{
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::string line, argument;
  while (std::getline(in, argument, '\0'))
  {
    const bool plain =
        !argument.empty() && argument.find_first_of(" \t\n'\"\\$`*?;&|<>()") == std::string::npos;
    std::string quoted = "'";
    for (char c : argument)
    {
      quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    }
    line += (line.empty() ? "" : " ") + (plain ? argument : quoted + "'");
  }
  return line.empty() ? "<command>" : line;
}

} // namespace tubular
