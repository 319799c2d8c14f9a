#pragma once

// Files for the tests: scratch names in the test's temporary folder, whole-file reads and
// writes, and the message of a refusal. Header-only.

#include "Core/Errors.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace tubular::test
{

/// A path in the test's temporary folder, unique to this process: <tmp>/<prefix>-<pid>-<name>.
inline std::string scratchPath(const std::string& prefix, const std::string& name)
{
  return ::testing::TempDir() + prefix + "-" + std::to_string(::getpid()) + "-" + name;
}

/// The bytes of a file ("" when it cannot be read).
inline std::string fileBytes(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  std::ostringstream content;
  content << in.rdbuf();
  return content.str();
}

inline void writeFileBytes(const std::string& path, const std::string& bytes)
{
  std::ofstream(path, std::ios::binary) << bytes;
}

/// The message of the tubular::Error that `work` throws, or "" when it throws none.
template <typename Work>
std::string refusalOf(Work&& work)
{
  try
  {
    work();
  }
  catch (const tubular::Error& error)
  {
    return error.what();
  }
  return "";
}

/// The message of the refusal of `work` run in a child process whose address space may not
/// grow beyond `bytes`: a reader that believed a header claiming billions of elements and tried
/// to allocate or read them fails there ("not enough memory", or a crash) instead of refusing
/// the file for what it is. "crashed" when the child died; "" when `work` refused nothing.
template <typename Work>
std::string refusalUnderMemoryLimit(rlim_t bytes, Work&& work)
{
  int channel[2];
  if (::pipe(channel) != 0)
  {
    return "no pipe";
  }
  const pid_t child = fork();
  if (child == 0)
  {
    ::close(channel[0]);
    const rlimit limit{bytes, bytes};
    setrlimit(RLIMIT_AS, &limit);
    std::string message;
    try
    {
      message = refusalOf(work);
    }
    catch (const std::bad_alloc&)
    {
      message = "not enough memory";
    }
    const ssize_t written = ::write(channel[1], message.data(), message.size());
    _exit(written == static_cast<ssize_t>(message.size()) ? 0 : 1);
  }
  ::close(channel[1]);
  std::string message;
  char buffer[512];
  for (ssize_t n; (n = ::read(channel[0], buffer, sizeof buffer)) > 0;)
  {
    message.append(buffer, static_cast<size_t>(n));
  }
  ::close(channel[0]);
  int status = 0;
  waitpid(child, &status, 0);
  return WIFEXITED(status) && WEXITSTATUS(status) == 0 ? message : "crashed";
}

/// How a write run under a file size limit ended (see writeUnderSizeLimit).
enum class LimitedWrite
{
  Succeeded,       // the write did not notice the limit
  FailedWithCause, // it threw an Error whose message gives the cause
  FailedWithoutCause,
  Crashed,
};

/// Runs `write` in a child process whose files may not grow beyond `bytes` (a write beyond
/// fails with EFBIG, as on a full disk), and says how it ended.
template <typename Write>
LimitedWrite writeUnderSizeLimit(rlim_t bytes, Write&& write)
{
  const pid_t child = fork();
  if (child == 0)
  {
    std::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{bytes, bytes};
    setrlimit(RLIMIT_FSIZE, &limit);
    const std::string message = refusalOf(write);
    _exit(message.empty() ? 0 : message.find("File too large") != std::string::npos ? 3 : 4);
  }
  int status = 0;
  waitpid(child, &status, 0);
  if (!WIFEXITED(status))
  {
    return LimitedWrite::Crashed;
  }
  switch (WEXITSTATUS(status))
  {
  case 0:
    return LimitedWrite::Succeeded;
  case 3:
    return LimitedWrite::FailedWithCause;
  case 4:
    return LimitedWrite::FailedWithoutCause;
  default:
    return LimitedWrite::Crashed;
  }
}

/// The names of the entries of a folder, sorted.
inline std::vector<std::string> folderEntries(const std::string& folder)
{
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(folder))
  {
    names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

} // namespace tubular::test
