#pragma once

#include <string>

namespace tubular
{

/// Writing a file in two steps so that a failure never leaves a half-written file: write to
/// temporaryPath(), then commit() renames it into place (or discard() removes it).
class AtomicFile
{
public:
  explicit AtomicFile(std::string path);
  /// Removes the temporary file unless it was committed.
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  /// A hidden name in the same folder (so the rename stays on one file system), ending with the
  /// final name.
  const std::string& temporaryPath() const { return temporary_; }
  const std::string& path() const { return path_; }
  /// Renames the temporary file to the final path; throws InvalidInputError on failure.
  void commit();

private:
  std::string path_;
  std::string temporary_;
  bool committed_ = false;
};

/// True when both paths name the same existing file (after resolving links and relative parts).
bool isSameFile(const std::string& a, const std::string& b);

} // namespace tubular
