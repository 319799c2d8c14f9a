#include "IO/FileProblem.h"

#include "Core/Errors.h"

#include <cerrno>
#include <cstring>
#include <sys/stat.h>
#include <unistd.h>

namespace tubular
{

std::string fileProblem(const std::string& path, PathKind kind)
{
  if (path.empty())
  {
    return "no file was given";
  }
  struct stat link;
  if (::lstat(path.c_str(), &link) != 0)
  {
    return errno == ENOTDIR  ? "no such file or folder (a part of the path is not a folder)"
           : errno == EACCES ? "cannot be reached (" + std::string(std::strerror(errno)) + ")"
                             : "no such file or folder";
  }
  struct stat target;
  if (::stat(path.c_str(), &target) != 0)
  {
    const int cause = errno;
    if (S_ISLNK(link.st_mode) && cause == ELOOP)
    {
      return "is a loop of symbolic links";
    }
    if (S_ISLNK(link.st_mode) && cause == ENOENT)
    {
      std::string to(4096, '\0');
      const ssize_t n = ::readlink(path.c_str(), to.data(), to.size() - 1);
      to.resize(n > 0 ? static_cast<size_t>(n) : 0);
      return "is a symbolic link to '" + to + "', which does not exist";
    }
    return "cannot be reached (" + std::string(std::strerror(cause)) + ")";
  }
  if (S_ISDIR(target.st_mode))
  {
    if (kind != PathKind::FileOrFolder)
    {
      return "is a folder, not a file";
    }
    if (::access(path.c_str(), R_OK | X_OK) != 0)
    {
      return "cannot be read (" + std::string(std::strerror(errno)) + ")";
    }
    return "";
  }
  if (S_ISFIFO(target.st_mode))
  {
    return "is a named pipe (FIFO), not a file";
  }
  if (S_ISSOCK(target.st_mode))
  {
    return "is a socket, not a file";
  }
  if (S_ISCHR(target.st_mode) || S_ISBLK(target.st_mode))
  {
    return "is a device, not a file";
  }
  if (!S_ISREG(target.st_mode))
  {
    return "is not a regular file";
  }
  if (::access(path.c_str(), R_OK) != 0)
  {
    return "cannot be read (" + std::string(std::strerror(errno)) + ")";
  }
  return "";
}

void requireReadable(const std::string& path, PathKind kind, const std::string& role)
{
  const std::string problem = fileProblem(path, kind);
  if (!problem.empty())
  {
    throw InvalidInputError((role.empty() ? "" : role + " ") + "'" + path + "': " + problem);
  }
}

} // namespace tubular
