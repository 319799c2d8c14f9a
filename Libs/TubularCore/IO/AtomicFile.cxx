#include "IO/AtomicFile.h"

#include "Core/Errors.h"

#include <cstdio>
#include <filesystem>
#include <unistd.h>

namespace tubular
{

AtomicFile::AtomicFile(std::string path) : path_(std::move(path))
{
  const auto slash = path_.find_last_of('/');
  const std::string directory = slash == std::string::npos ? "" : path_.substr(0, slash + 1);
  const std::string name = slash == std::string::npos ? path_ : path_.substr(slash + 1);
  // Keep the name at the end: some writers insist on their extension.
  temporary_ = directory + ".partial-" + std::to_string(::getpid()) + "-" + name;
}

AtomicFile::~AtomicFile()
{
  if (!committed_)
  {
    std::remove(temporary_.c_str());
  }
}

void AtomicFile::commit()
{
  if (std::rename(temporary_.c_str(), path_.c_str()) != 0)
  {
    throw InvalidInputError("'" + path_ + "': could not be written (rename failed)");
  }
  committed_ = true;
}

bool isSameFile(const std::string& a, const std::string& b)
{
  std::error_code error;
  return std::filesystem::equivalent(a, b, error) && !error;
}

} // namespace tubular
