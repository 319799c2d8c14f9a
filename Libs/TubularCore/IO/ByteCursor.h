#pragma once

// Reading a file held in memory, for the project's own checked readers (legacy VTK, PLY): every
// read checks the bytes that are left, so that a count a header claims is compared with the
// file's length before anything is allocated for it. Internal to IO/.

#include "Core/Errors.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <string>

namespace tubular::detail
{

/// The whole content of a regular file. Throws InvalidInputError (without the file name) saying
/// why it cannot be read.
std::string readFileBytes(const std::string& path);

/// The reason of the last failed system call, as text ("No space left on device").
inline std::string systemReason(int error = errno)
{
  return std::strerror(error);
}

/// A position in a byte buffer with bounds-checked reads.
class ByteCursor
{
public:
  explicit ByteCursor(const std::string& bytes) : bytes_(&bytes) {}

  size_t position() const { return position_; }
  /// Moves to `position` (at most the end of the buffer).
  void seek(size_t position) { position_ = std::min(position, bytes_->size()); }
  size_t remaining() const { return bytes_->size() - position_; }
  bool atEnd() const { return position_ >= bytes_->size(); }
  const std::string& bytes() const { return *bytes_; }

  /// Skips spaces, tabs, carriage returns and newlines.
  void skipWhitespace()
  {
    while (position_ < bytes_->size() && isSpace((*bytes_)[position_]))
    {
      ++position_;
    }
  }

  /// The next whitespace-separated word ("" at the end of the buffer).
  std::string word()
  {
    skipWhitespace();
    const size_t start = position_;
    while (position_ < bytes_->size() && !isSpace((*bytes_)[position_]))
    {
      ++position_;
    }
    return bytes_->substr(start, position_ - start);
  }

  /// Whether the next word is `keyword` (compared without case); does not move.
  bool nextWordIs(const std::string& keyword) const
  {
    size_t at = position_;
    while (at < bytes_->size() && isSpace((*bytes_)[at]))
    {
      ++at;
    }
    if (bytes_->size() - at < keyword.size())
    {
      return false;
    }
    for (size_t k = 0; k < keyword.size(); ++k)
    {
      if (std::tolower(static_cast<unsigned char>((*bytes_)[at + k])) !=
          std::tolower(static_cast<unsigned char>(keyword[k])))
      {
        return false;
      }
    }
    return at + keyword.size() == bytes_->size() || isSpace((*bytes_)[at + keyword.size()]);
  }

  /// The rest of the current line without its end ("\n" or "\r\n"); moves past the end.
  std::string line()
  {
    const size_t end = bytes_->find('\n', position_);
    const size_t stop = end == std::string::npos ? bytes_->size() : end;
    std::string text = bytes_->substr(position_, stop - position_);
    position_ = end == std::string::npos ? bytes_->size() : end + 1;
    if (!text.empty() && text.back() == '\r')
    {
      text.pop_back();
    }
    return text;
  }

  /// Throws InvalidInputError when fewer than `count` bytes are left. `what` names them.
  void require(std::uint64_t count, const std::string& what) const
  {
    if (count > remaining())
    {
      throw InvalidInputError("the file is truncated: " + what + " needs " + std::to_string(count) +
                              " bytes but only " + std::to_string(remaining()) + " are left");
    }
  }

  /// `count` raw bytes; throws when fewer are left.
  const char* take(std::uint64_t count, const std::string& what)
  {
    require(count, what);
    const char* data = bytes_->data() + position_;
    position_ += static_cast<size_t>(count);
    return data;
  }

  static bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

private:
  const std::string* bytes_;
  size_t position_ = 0;
};

/// a * b, or InvalidInputError naming `what` when the product does not fit in 62 bits.
inline std::uint64_t checkedProduct(std::uint64_t a, std::uint64_t b, const std::string& what)
{
  constexpr std::uint64_t limit = std::uint64_t(1) << 62;
  if (a != 0 && b > limit / a)
  {
    throw InvalidInputError(what + " is impossibly large (" + std::to_string(a) + " x " +
                            std::to_string(b) + ")");
  }
  return a * b;
}

/// Parses a whole word as a count in [0, limit]; throws InvalidInputError naming `what`.
std::uint64_t parseCount(const std::string& word, const std::string& what,
                         std::uint64_t limit = UINT64_MAX / 64);

} // namespace tubular::detail
