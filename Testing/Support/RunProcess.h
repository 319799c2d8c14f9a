#pragma once

// Runs a command line for the tests and captures what it printed. Header-only, POSIX.

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace tubular::test
{

struct ProcessResult
{
  int exitCode = -1;
  std::string out;
  std::string err;
};

inline std::string quoted(const std::string& argument)
{
  std::string result = "'";
  for (char c : argument)
  {
    result += c == '\'' ? std::string("'\\''") : std::string(1, c);
  }
  return result + "'";
}

inline std::string slurp(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  std::ostringstream content;
  content << in.rdbuf();
  return content.str();
}

/// Runs `program` with `arguments`; stdout and stderr are captured separately.
inline ProcessResult runProcess(const std::string& program,
                                const std::vector<std::string>& arguments)
{
  static int counter = 0;
  const std::string stem =
      "/tmp/tubular-process-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
  std::string command = quoted(program);
  for (const auto& argument : arguments)
  {
    command += " " + quoted(argument);
  }
  command += " >" + stem + ".out 2>" + stem + ".err";
  const int status = std::system(command.c_str());
  ProcessResult result;
  result.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  result.out = slurp(stem + ".out");
  result.err = slurp(stem + ".err");
  std::remove((stem + ".out").c_str());
  std::remove((stem + ".err").c_str());
  return result;
}

inline bool fileExists(const std::string& path)
{
  return std::ifstream(path).good();
}

} // namespace tubular::test
