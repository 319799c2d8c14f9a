#pragma once

// Why a path cannot be opened for reading, in words a user acts on: a dangling link names its
// target, a loop of links, a named pipe or a device (which would block or never end), a folder
// where a file is wanted, a permission.

#include <string>

namespace tubular
{

enum class PathKind
{
  File,         // a regular file
  FileOrFolder, // a regular file or a folder (a DICOM series)
};

/// "" when `path` (after its links) is a readable regular file, or a folder where `kind`
/// allows one; otherwise the reason, without the path: "no such file or folder", "is a
/// symbolic link to 'x', which does not exist", "is a loop of symbolic links", "is a named pipe
/// (FIFO), not a file", "is a device, not a file", "is a socket, not a file", "is a folder, not
/// a file", "cannot be read (Permission denied)".
std::string fileProblem(const std::string& path, PathKind kind = PathKind::File);

/// Throws InvalidInputError "'<path>': <problem>" (with `role` before the path when given, as
/// in "subject table 'x': ...") when fileProblem() finds one.
void requireReadable(const std::string& path, PathKind kind = PathKind::File,
                     const std::string& role = "");

} // namespace tubular
