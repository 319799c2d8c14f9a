#pragma once

// An output folder that a command fills as a whole. Its marker file (".<module>") says who
// wrote it, whether it is complete, and lists every file written with its digest, so that:
// - a folder is replaced only when it holds nothing but what the module itself wrote, and never
//   when an input lies in it;
// - a reader can tell a complete folder from one a killed run left, and find damaged files;
// - the content is assembled in a temporary folder beside it that takes its name only when
//   complete; debris of killed runs (the temporary folders, a folder moved aside) is cleared, or
//   put back, by the next run.

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace tubular
{

/// What a marker file says.
struct FolderManifest
{
  std::string module;
  int format = 0; // 2 lists the files; 1 (earlier versions) lists none
  bool complete = false;
  /// Each file written, relative path -> digest (IO/Digest.h).
  std::map<std::string, std::string> files;
  /// Sub-folders that are the module's as a whole (their own files are not listed).
  std::vector<std::string> folders;
};

/// The manifest of `folder`'s marker, or nothing when it has none. Throws InvalidInputError when
/// the marker cannot be read or is not a manifest.
std::optional<FolderManifest> readFolderManifest(const std::string& folder,
                                                 const std::string& marker);

/// The complete manifest of what `folder` holds now: every file but the marker with its digest,
/// and `folders` (the module's as a whole) listed without their files.
FolderManifest describeFolder(const std::string& folder, const std::string& marker,
                              const std::string& module,
                              const std::vector<std::string>& folders = {});

/// Writes `manifest` as `folder`'s marker (atomically).
void writeFolderManifest(const std::string& folder, const std::string& marker,
                         const FolderManifest& manifest);

/// Checks every file the manifest lists against its digest; throws InvalidInputError naming the
/// folder and the first file that is missing or damaged. `only`: these files alone.
void verifyFolder(const std::string& folder, const FolderManifest& manifest,
                  const std::vector<std::string>& only = {});

/// Throws InvalidInputError naming the first file the manifest lists that is not in `folder`
/// (a cheap check of the whole folder; the digests are checked as files are read).
void requireListedFiles(const std::string& folder, const FolderManifest& manifest);

/// True when `path` is `folder` or lies inside it (links and ".." resolved; neither need exist).
bool isInsideFolder(const std::string& path, const std::string& folder);

/// Throws InvalidInputError unless `folder` may receive `module`'s output: it does not exist
/// (its parent does), is empty, or carries `marker` and holds only the files that marker lists;
/// and neither it nor anything in it is one of `inputs`. First clears the debris of killed runs
/// beside it (see removeDeadRunsDebris()).
void checkOutputFolder(const std::string& folder, const std::string& marker,
                       const std::string& module, const std::vector<std::string>& inputs);

/// Removes `folder`.partial-<pid> folders and hidden .partial-<pid>-* files inside `folder` of
/// processes that no longer run, and puts back `folder`.old-<pid> when `folder` itself is
/// missing (a run killed between its two renames); removes it otherwise.
void removeDeadRunsDebris(const std::string& folder);

/// Keeps other runs out of an output folder while this one writes it: a lock (flock) on a
/// hidden file beside the folder, released when the object goes or the process ends (killed
/// too). Throws InvalidInputError naming the process that holds it.
class FolderLock
{
public:
  FolderLock(const std::string& folder, const std::string& module);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

private:
  std::string path_;
  int descriptor_ = -1;
};

class StagedFolder
{
public:
  /// Creates the temporary folder beside `folder`.
  StagedFolder(const std::string& folder, const std::string& marker, const std::string& module);
  /// Removes the temporary folder unless commit() succeeded.
  ~StagedFolder();
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;

  /// Where to write: the temporary folder.
  const std::string& path() const { return staging_; }
  /// `name` inside it.
  std::string file(const std::string& name) const;
  /// Moves the folder `from`, when it exists, into the staged folder as `name` at commit(); its
  /// content counts as the module's own.
  void adopt(const std::string& from, const std::string& name);
  /// Writes the marker (complete, every file with its digest), then replaces `folder` (its
  /// previous content, written by the module, goes) by the staged one.
  void commit();

private:
  std::string folder_, staging_, marker_, module_;
  std::vector<std::pair<std::string, std::string>> adopted_; // from, name
  bool committed_ = false;
};

} // namespace tubular
