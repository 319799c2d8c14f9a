#pragma once

#include <initializer_list>
#include <memory>
#include <streambuf>
#include <string>
#include <string_view>
#include <vector>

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
  int slot_ = -1; // where the interruption handler finds the temporary name
};

/// Files written together: each under a temporary name, all renamed into place by commit();
/// the destructor removes the temporary files that were not committed.
class OutputFileSet
{
public:
  OutputFileSet();
  ~OutputFileSet();
  OutputFileSet(const OutputFileSet&) = delete;
  OutputFileSet& operator=(const OutputFileSet&) = delete;

  /// The temporary name to write `path` under (the same one when asked again).
  std::string stage(const std::string& path);
  /// Renames every staged file into place; throws InvalidInputError on failure.
  void commit();
  /// `message` with every temporary name replaced by the final one, for the user.
  std::string withFinalNames(std::string message) const;

private:
  struct Files;
  std::unique_ptr<Files> files_;
};

/// Writes the `parts`, one after the other, to the file `path` (created or truncated), checking
/// every write and the close, so that a full disk or a file size limit is an error, not a short
/// file. Throws InvalidInputError naming `path` (or `shownAs`) and the cause.
void writeBytes(const std::string& path, std::initializer_list<std::string_view> parts,
                const std::string& shownAs = "");

/// writeBytes() to a temporary name, then renamed to `path`: a failure leaves `path` as it was.
void writeFileAtomically(const std::string& path, std::initializer_list<std::string_view> parts);

/// An output stream buffer on a file that checks every system call: a full disk or a file size
/// limit stops the writes and is kept as error() (an errno value), so a writer that only sees
/// a failed stream can still say why. Seekable, for writers that go back to fill in offsets.
class CheckedFileBuffer : public std::streambuf
{
public:
  /// Creates or truncates `path`; error() is set when that fails.
  explicit CheckedFileBuffer(const std::string& path);
  ~CheckedFileBuffer() override;
  CheckedFileBuffer(const CheckedFileBuffer&) = delete;
  CheckedFileBuffer& operator=(const CheckedFileBuffer&) = delete;

  /// Writes what is buffered and closes the file; false (with error()) when anything failed.
  bool close();
  int error() const { return error_; }

protected:
  int_type overflow(int_type c) override;
  std::streamsize xsputn(const char* data, std::streamsize count) override;
  int sync() override;
  pos_type seekoff(off_type offset, std::ios_base::seekdir direction,
                   std::ios_base::openmode which) override;
  pos_type seekpos(pos_type position, std::ios_base::openmode which) override;

private:
  bool drain();
  int file_ = -1;
  int error_ = 0;
  std::vector<char> buffer_;
};

/// True when both paths name the same existing file (after resolving links and relative parts).
bool isSameFile(const std::string& a, const std::string& b);

/// True when both paths name the same file, existing or not: the same existing file, or the
/// same name once made absolute with links and "." and ".." resolved.
bool namesSameFile(const std::string& a, const std::string& b);

/// From now on an interruption (SIGINT, SIGTERM, SIGHUP) removes the temporary files of every
/// unfinished AtomicFile, prints "<program>: interrupted; no output was written" on stderr and
/// exits with 128 + the signal's number, so that a cancelled run leaves nothing half-written. A
/// file size limit no longer kills the process (SIGXFSZ is ignored): the write fails instead.
void removePartialFilesOnInterrupt(const std::string& program);

} // namespace tubular
