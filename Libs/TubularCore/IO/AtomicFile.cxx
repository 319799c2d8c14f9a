#include "IO/AtomicFile.h"

#include "Core/Errors.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <map>
#include <unistd.h>

namespace tubular
{

namespace
{

// The temporary files being written, for the interruption handler: fixed slots of plain
// characters, since a signal handler may only read memory and call unlink().
constexpr int kSlots = 256;
constexpr size_t kPathLength = 4096;
std::array<std::atomic<bool>, kSlots> slotClaimed{}; // taken by a writer
std::array<std::atomic<bool>, kSlots> slotReady{};   // its path is complete
char slotPath[kSlots][kPathLength];
char interruptMessage[512] = "interrupted; no output was written\n";

int registerTemporary(const std::string& path)
{
  if (path.size() >= kPathLength)
  {
    return -1;
  }
  for (int k = 0; k < kSlots; ++k)
  {
    bool expected = false;
    if (slotClaimed[k].compare_exchange_strong(expected, true))
    {
      std::memcpy(slotPath[k], path.c_str(), path.size() + 1);
      slotReady[k] = true;
      return k;
    }
  }
  return -1;
}

void unregisterTemporary(int slot)
{
  if (slot >= 0)
  {
    slotReady[slot] = false;
    slotClaimed[slot] = false;
  }
}

extern "C" void removePartialFilesAndExit(int signal)
{
  for (int k = 0; k < kSlots; ++k)
  {
    if (slotReady[k].load())
    {
      ::unlink(slotPath[k]);
    }
  }
  const ssize_t ignored = ::write(2, interruptMessage, std::strlen(interruptMessage));
  (void)ignored;
  ::_exit(128 + signal);
}

// Removes ".partial-<pid>-<name>" files in `directory` that writers of `name` which no longer
// run (killed before they could clean up) left behind.
void removeDeadPartials(const std::string& directory, const std::string& name)
{
  namespace fs = std::filesystem;
  std::error_code error;
  const std::string prefix = ".partial-", suffix = "-" + name;
  for (const auto& entry : fs::directory_iterator(directory.empty() ? "." : directory, error))
  {
    const std::string n = entry.path().filename().string();
    if (n.size() <= prefix.size() + suffix.size() || n.compare(0, prefix.size(), prefix) != 0 ||
        n.compare(n.size() - suffix.size(), suffix.size(), suffix) != 0)
    {
      continue;
    }
    const std::string digits = n.substr(prefix.size(), n.size() - prefix.size() - suffix.size());
    if (digits.empty() || digits.size() > 9 ||
        digits.find_first_not_of("0123456789") != std::string::npos)
    {
      continue;
    }
    const pid_t pid = static_cast<pid_t>(std::stol(digits));
    const bool runs = pid > 0 && (::kill(pid, 0) == 0 || errno == EPERM);
    if (!runs && entry.is_regular_file(error))
    {
      fs::remove(entry.path(), error);
    }
  }
}

} // namespace

AtomicFile::AtomicFile(std::string path) : path_(std::move(path))
{
  const auto slash = path_.find_last_of('/');
  const std::string directory = slash == std::string::npos ? "" : path_.substr(0, slash + 1);
  const std::string name = slash == std::string::npos ? path_ : path_.substr(slash + 1);
  removeDeadPartials(directory, name);
  // Keep the name at the end: some writers insist on their extension.
  temporary_ = directory + ".partial-" + std::to_string(::getpid()) + "-" + name;
  slot_ = registerTemporary(temporary_);
}

AtomicFile::~AtomicFile()
{
  if (!committed_)
  {
    std::remove(temporary_.c_str());
  }
  unregisterTemporary(slot_);
}

void AtomicFile::commit()
{
  if (std::rename(temporary_.c_str(), path_.c_str()) != 0)
  {
    throw InvalidInputError("'" + path_ + "': could not be written (" + std::strerror(errno) + ")");
  }
  committed_ = true;
  unregisterTemporary(slot_);
  slot_ = -1;
}

struct OutputFileSet::Files
{
  std::map<std::string, std::unique_ptr<AtomicFile>> byPath;
};

OutputFileSet::OutputFileSet() : files_(std::make_unique<Files>()) {}

OutputFileSet::~OutputFileSet() = default;

std::string OutputFileSet::stage(const std::string& path)
{
  auto& file = files_->byPath[path];
  if (!file)
  {
    file = std::make_unique<AtomicFile>(path);
  }
  return file->temporaryPath();
}

void OutputFileSet::commit()
{
  for (auto& [path, file] : files_->byPath)
  {
    if (!std::filesystem::exists(file->temporaryPath()))
    {
      throw InvalidInputError("'" + path + "': the output was not written");
    }
  }
  for (auto& [path, file] : files_->byPath)
  {
    file->commit();
  }
}

std::string OutputFileSet::withFinalNames(std::string message) const
{
  for (const auto& [path, file] : files_->byPath)
  {
    const std::string& temporary = file->temporaryPath();
    for (auto at = message.find(temporary); at != std::string::npos;
         at = message.find(temporary, at + path.size()))
    {
      message.replace(at, temporary.size(), path);
    }
  }
  return message;
}

void writeBytes(const std::string& path, std::initializer_list<std::string_view> parts,
                const std::string& shownAs)
{
  const std::string name = shownAs.empty() ? path : shownAs;
  const auto fail = [&name](int error)
  {
    return InvalidInputError("'" + name + "': could not be written (" + std::strerror(error) + ")");
  };
  const int file = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (file < 0)
  {
    throw fail(errno);
  }
  for (const std::string_view part : parts)
  {
    size_t written = 0;
    while (written < part.size())
    {
      const ssize_t count = ::write(file, part.data() + written, part.size() - written);
      if (count < 0 && errno == EINTR)
      {
        continue;
      }
      if (count <= 0)
      {
        const int error = count < 0 ? errno : ENOSPC;
        ::close(file);
        throw fail(error);
      }
      written += static_cast<size_t>(count);
    }
  }
  if (::close(file) != 0)
  {
    throw fail(errno);
  }
}

void writeFileAtomically(const std::string& path, std::initializer_list<std::string_view> parts)
{
  AtomicFile file(path);
  writeBytes(file.temporaryPath(), parts, path);
  file.commit();
}

CheckedFileBuffer::CheckedFileBuffer(const std::string& path) : buffer_(1 << 20)
{
  file_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (file_ < 0)
  {
    error_ = errno;
  }
  setp(buffer_.data(), buffer_.data() + buffer_.size());
}

CheckedFileBuffer::~CheckedFileBuffer()
{
  close();
}

bool CheckedFileBuffer::drain()
{
  const char* data = pbase();
  size_t left = static_cast<size_t>(pptr() - pbase());
  while (left > 0 && error_ == 0)
  {
    const ssize_t count = ::write(file_, data, left);
    if (count < 0 && errno == EINTR)
    {
      continue;
    }
    if (count <= 0)
    {
      error_ = count < 0 ? errno : ENOSPC;
      break;
    }
    data += count;
    left -= static_cast<size_t>(count);
  }
  setp(buffer_.data(), buffer_.data() + buffer_.size());
  return error_ == 0;
}

CheckedFileBuffer::int_type CheckedFileBuffer::overflow(int_type c)
{
  if (!drain())
  {
    return traits_type::eof();
  }
  if (!traits_type::eq_int_type(c, traits_type::eof()))
  {
    *pptr() = traits_type::to_char_type(c);
    pbump(1);
  }
  return traits_type::not_eof(c);
}

std::streamsize CheckedFileBuffer::xsputn(const char* data, std::streamsize count)
{
  std::streamsize done = 0;
  while (done < count && error_ == 0)
  {
    const std::streamsize room = epptr() - pptr();
    if (room == 0)
    {
      if (!drain())
      {
        break;
      }
      continue;
    }
    const std::streamsize chunk = std::min(room, count - done);
    std::memcpy(pptr(), data + done, static_cast<size_t>(chunk));
    pbump(static_cast<int>(chunk));
    done += chunk;
  }
  return done;
}

int CheckedFileBuffer::sync()
{
  return drain() ? 0 : -1;
}

CheckedFileBuffer::pos_type CheckedFileBuffer::seekoff(off_type offset,
                                                       std::ios_base::seekdir direction,
                                                       std::ios_base::openmode)
{
  if (!drain())
  {
    return pos_type(off_type(-1));
  }
  const int whence = direction == std::ios_base::beg   ? SEEK_SET
                     : direction == std::ios_base::cur ? SEEK_CUR
                                                       : SEEK_END;
  const off_t position = ::lseek(file_, static_cast<off_t>(offset), whence);
  if (position < 0)
  {
    error_ = errno;
    return pos_type(off_type(-1));
  }
  return pos_type(off_type(position));
}

CheckedFileBuffer::pos_type CheckedFileBuffer::seekpos(pos_type position,
                                                       std::ios_base::openmode which)
{
  return seekoff(off_type(position), std::ios_base::beg, which);
}

bool CheckedFileBuffer::close()
{
  if (file_ < 0)
  {
    return error_ == 0;
  }
  drain();
  if (::close(file_) != 0 && error_ == 0)
  {
    error_ = errno;
  }
  file_ = -1;
  return error_ == 0;
}

bool namesSameFile(const std::string& a, const std::string& b)
{
  if (isSameFile(a, b))
  {
    return true;
  }
  std::error_code error;
  const auto resolved = [&error](const std::string& path)
  { return std::filesystem::weakly_canonical(std::filesystem::absolute(path, error), error); };
  const std::filesystem::path first = resolved(a), second = resolved(b);
  return !error && first == second;
}

void removePartialFilesOnInterrupt(const std::string& program)
{
  const std::string message = program + ": interrupted; no output was written\n";
  std::strncpy(interruptMessage, message.c_str(), sizeof(interruptMessage) - 1);
  struct sigaction action;
  std::memset(&action, 0, sizeof(action));
  action.sa_handler = removePartialFilesAndExit;
  sigemptyset(&action.sa_mask);
  for (int signal : {SIGINT, SIGTERM, SIGHUP})
  {
    ::sigaction(signal, &action, nullptr);
  }
  // A file size limit (ulimit -f) then fails the write that passes it (EFBIG), which the
  // writers report and clean up after, instead of killing the process in the middle of it.
  ::signal(SIGXFSZ, SIG_IGN);
}

bool isSameFile(const std::string& a, const std::string& b)
{
  std::error_code error;
  return std::filesystem::equivalent(a, b, error) && !error;
}

} // namespace tubular
