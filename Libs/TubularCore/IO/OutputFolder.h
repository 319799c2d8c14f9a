#pragma once

// An output folder that a command fills as a whole: it is new, empty, or marked as written by
// the same module before (never someone else's files), and its content is assembled in a
// temporary folder beside it that takes its name only when complete.

#include <string>

namespace tubular
{

/// Throws InvalidInputError unless `folder` may receive `module`'s output: it does not exist
/// (its parent does), is empty, or carries `marker`; and it is not `inputFolder`.
void checkOutputFolder(const std::string& folder, const std::string& marker,
                       const std::string& module, const std::string& inputFolder);

class StagedFolder
{
public:
  /// Creates the temporary folder beside `folder` and writes the marker into it.
  StagedFolder(const std::string& folder, const std::string& marker, const std::string& module);
  /// Removes the temporary folder unless commit() succeeded.
  ~StagedFolder();
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;

  /// Where to write: the temporary folder.
  const std::string& path() const { return staging_; }
  /// `name` inside it.
  std::string file(const std::string& name) const;
  /// Replaces `folder` (its previous content, written by the module, goes) by the staged one.
  void commit();

private:
  std::string folder_, staging_;
  bool committed_ = false;
};

} // namespace tubular
