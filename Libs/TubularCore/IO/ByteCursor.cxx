#include "IO/ByteCursor.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <memory>
#include <sys/stat.h>

namespace tubular::detail
{

std::string readFileBytes(const std::string& path)
{
  struct stat info;
  if (::stat(path.c_str(), &info) != 0)
  {
    throw InvalidInputError("cannot be read (" + systemReason() + ")");
  }
  if (!S_ISREG(info.st_mode))
  {
    throw InvalidInputError("is not a regular file");
  }
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"),
                                                       &std::fclose);
  if (!file)
  {
    throw InvalidInputError("cannot be opened for reading (" + systemReason() + ")");
  }
  std::string bytes(static_cast<size_t>(info.st_size), '\0');
  const size_t read = bytes.empty() ? 0 : std::fread(bytes.data(), 1, bytes.size(), file.get());
  if (read != bytes.size())
  {
    throw InvalidInputError("could not be read completely (" + systemReason() + ")");
  }
  return bytes;
}

std::uint64_t parseCount(const std::string& word, const std::string& what, std::uint64_t limit)
{
  if (word.empty() ||
      !std::all_of(word.begin(), word.end(), [](unsigned char c) { return std::isdigit(c) != 0; }))
  {
    throw InvalidInputError(what + " is not a count: '" + word.substr(0, 40) + "'");
  }
  if (word.size() > 19)
  {
    throw InvalidInputError(what + " " + word.substr(0, 40) + " is out of range");
  }
  const std::uint64_t value = std::stoull(word);
  if (value > limit)
  {
    throw InvalidInputError(what + " " + word + " is out of range (at most " +
                            std::to_string(limit) + ")");
  }
  return value;
}

} // namespace tubular::detail
