#pragma once

// Files for the tests: scratch names in the test's temporary folder, whole-file reads and
// writes, and the message of a refusal. Header-only.

#include "Core/Errors.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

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

} // namespace tubular::test
