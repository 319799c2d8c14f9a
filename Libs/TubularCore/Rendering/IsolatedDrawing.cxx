#include "Rendering/IsolatedDrawing.h"

#include <cerrno>
#include <csignal>
#include <cstring>
#include <exception>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace tubular
{

std::string drawInChildProcess(const std::function<void()>& draw)
{
  int channel[2];
  if (::pipe(channel) != 0)
  {
    return std::string("no pipe to a drawing process (") + std::strerror(errno) + ")";
  }
  const pid_t child = ::fork();
  if (child < 0)
  {
    ::close(channel[0]);
    ::close(channel[1]);
    return std::string("no drawing process could be started (") + std::strerror(errno) + ")";
  }
  if (child == 0)
  {
    ::close(channel[0]);
    // The parent's interruption handler removes the parent's unfinished files; the child's
    // interruption is the parent's business.
    for (int s : {SIGINT, SIGTERM, SIGHUP})
    {
      ::signal(s, SIG_DFL);
    }
    std::string failure;
    try
    {
      draw();
    }
    catch (const std::exception& error)
    {
      failure = error.what();
    }
    catch (...)
    {
      failure = "an unknown error";
    }
    if (!failure.empty())
    {
      const ssize_t ignored = ::write(channel[1], failure.data(), failure.size());
      (void)ignored;
    }
    ::_exit(failure.empty() ? 0 : 1);
  }
  ::close(channel[1]);
  std::string message;
  char buffer[512];
  for (ssize_t n; (n = ::read(channel[0], buffer, sizeof buffer)) != 0;)
  {
    if (n < 0)
    {
      if (errno == EINTR)
      {
        continue;
      }
      break;
    }
    message.append(buffer, static_cast<size_t>(n));
  }
  ::close(channel[0]);
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR)
  {
  }
  if (WIFSIGNALED(status))
  {
    const int signal = WTERMSIG(status);
    const char* name = ::strsignal(signal);
    return "the renderer was stopped by signal " + std::to_string(signal) + " (" +
           (name ? name : "unknown") + ")";
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
  {
    return message.empty() ? "the renderer failed" : message;
  }
  return "";
}

} // namespace tubular
