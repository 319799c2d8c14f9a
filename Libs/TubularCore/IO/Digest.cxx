#include "IO/Digest.h"

#include "Core/Errors.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

namespace fs = std::filesystem;

namespace tubular
{

namespace
{

struct Fnv
{
  std::uint64_t h = 1469598103934665603ull;
  void add(const char* data, size_t n)
  {
    for (size_t i = 0; i < n; ++i)
    {
      h = (h ^ static_cast<unsigned char>(data[i])) * 1099511628211ull;
    }
  }
  std::string hex() const
  {
    char out[17];
    std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(h));
    return out;
  }
};

void addFile(Fnv& fnv, const fs::path& path)
{
  std::error_code error;
  if (!fs::is_regular_file(path, error))
  {
    // A FIFO or a device could block the read for ever, or never end.
    throw InvalidInputError("'" + path.string() + "' is not a regular file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in)
  {
    throw InvalidInputError("'" + path.string() + "': cannot be read");
  }
  std::vector<char> buffer(1 << 20);
  while (in)
  {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    fnv.add(buffer.data(), static_cast<size_t>(in.gcount()));
  }
}

} // namespace

std::string contentDigest(const std::string& path)
{
  Fnv fnv;
  std::error_code error;
  if (fs::is_directory(path, error))
  {
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(path, error))
    {
      if (entry.is_regular_file(error))
      {
        files.push_back(entry.path());
      }
    }
    std::sort(files.begin(), files.end());
    for (const auto& f : files)
    {
      const std::string name = f.filename().string();
      fnv.add(name.data(), name.size());
      addFile(fnv, f);
    }
  }
  else
  {
    addFile(fnv, path);
  }
  return fnv.hex();
}

std::string textDigest(const std::string& text)
{
  Fnv fnv;
  fnv.add(text.data(), text.size());
  return fnv.hex();
}

} // namespace tubular
