#include "IO/ImageFileCheck.h"

#include "Core/Errors.h"
#include "IO/ByteCursor.h"

#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <vector>

namespace tubular::detail
{

namespace
{

namespace fs = std::filesystem;

// zlib's deflate reaches at most about 1032:1.
constexpr double kMaximumCompressionRatio = 1032.0;

// Voxel sizes outside 0.0001 to 10,000 (mm, or the file's units: micrometres and metres fall
// inside) are damage, not a scan: -1e30 from a broken writer gives a surface 1e31 mm across.
constexpr double kSmallestVoxelSize = 1e-4;
constexpr double kLargestVoxelSize = 1e4;
constexpr const char* kVoxelSizeRange = "a voxel size is a number from 0.0001 to 10000 mm";

bool plausibleVoxelSize(double size)
{
  return std::isfinite(size) && std::abs(size) >= kSmallestVoxelSize &&
         std::abs(size) <= kLargestVoxelSize;
}

std::string lower(std::string text)
{
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

bool endsWith(const std::string& text, const std::string& suffix)
{
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string trimmed(const std::string& text)
{
  const auto first = text.find_first_not_of(" \t\r\n");
  const auto last = text.find_last_not_of(" \t\r\n");
  return first == std::string::npos ? "" : text.substr(first, last - first + 1);
}

std::uint64_t fileSize(const std::string& path)
{
  std::error_code error;
  const auto size = fs::file_size(path, error);
  return error ? 0 : static_cast<std::uint64_t>(size);
}

// The first `count` bytes of a file (fewer when it is shorter).
std::string head(const std::string& path, size_t count)
{
  std::ifstream in(path, std::ios::binary);
  std::string bytes(count, '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(count));
  bytes.resize(static_cast<size_t>(in.gcount()));
  return bytes;
}

std::vector<std::string> words(const std::string& text)
{
  std::istringstream in(text);
  std::vector<std::string> result;
  std::string word;
  while (in >> word)
  {
    result.push_back(word);
  }
  return result;
}

// Positive integer sizes ("512 512 300"); `count` of them when count > 0.
std::vector<std::uint64_t> parseSizes(const std::string& text, size_t count,
                                      const std::string& what)
{
  std::vector<std::uint64_t> sizes;
  for (const std::string& word : words(text))
  {
    if (word.find_first_not_of("0123456789") != std::string::npos || word.size() > 12 ||
        std::stoull(word) == 0)
    {
      throw InvalidInputError(what + " '" + text.substr(0, 60) + "' are not positive integers");
    }
    sizes.push_back(std::stoull(word));
  }
  if (sizes.empty() || (count > 0 && sizes.size() != count))
  {
    throw InvalidInputError(what + " '" + text.substr(0, 60) + "' do not give " +
                            (count ? std::to_string(count) : std::string("any")) + " sizes");
  }
  return sizes;
}

double parseFinite(const std::string& word, bool& ok)
{
  char* end = nullptr;
  const double value = std::strtod(word.c_str(), &end);
  ok = !word.empty() && end && *end == '\0' && std::isfinite(value);
  return value;
}

std::string describeVoxels(const std::vector<std::uint64_t>& sizes, std::uint64_t bytes)
{
  std::string text;
  for (const auto size : sizes)
  {
    text += (text.empty() ? "" : " x ") + std::to_string(size);
  }
  return text + " voxels (" + std::to_string(bytes) + " bytes)";
}

std::uint64_t voxelBytes(const std::vector<std::uint64_t>& sizes, std::uint64_t elementBytes,
                         const std::string& what)
{
  std::uint64_t total = elementBytes;
  for (const auto size : sizes)
  {
    total = checkedProduct(total, size, what);
  }
  return total;
}

// Checks that the data of `path` from `offset` hold `needed` bytes, raw or compressed.
void checkDataLength(const std::string& path, std::uint64_t offset, std::uint64_t needed,
                     bool compressed, const std::vector<std::uint64_t>& sizes,
                     const std::string& what)
{
  const std::uint64_t size = fileSize(path);
  const std::uint64_t stored = size > offset ? size - offset : 0;
  const std::string announced = "its header announces " + describeVoxels(sizes, needed);
  if (!compressed)
  {
    if (stored < needed)
    {
      throw InvalidInputError("the " + what + " data are truncated: " + announced + " but " +
                              std::to_string(stored) + " bytes are there");
    }
    return;
  }
  if (static_cast<double>(needed) > kMaximumCompressionRatio * static_cast<double>(stored) + 1024)
  {
    throw InvalidInputError("the " + what + " data are truncated: " + announced + " but " +
                            std::to_string(stored) + " compressed bytes cannot hold that much");
  }
  bool whole = false;
  const std::uint64_t inflated = inflatedSize(path, offset, needed, &whole);
  if (inflated < needed)
  {
    // A stream that ended properly was written short; one without its end was cut or damaged.
    throw InvalidInputError("the " + what + " data are " +
                            (whole ? "truncated" : "truncated or damaged") + ": " + announced +
                            " but the compressed data hold " + std::to_string(inflated) + " bytes" +
                            (whole ? "" : " and stop before their end mark"));
  }
}

// ---------------------------------------------------------------------------------------- NRRD

std::uint64_t nrrdTypeBytes(const std::string& type)
{
  static const std::map<std::string, std::uint64_t> bytes = {{"signed char", 1},
                                                             {"int8", 1},
                                                             {"int8_t", 1},
                                                             {"uchar", 1},
                                                             {"unsigned char", 1},
                                                             {"uint8", 1},
                                                             {"uint8_t", 1},
                                                             {"short", 2},
                                                             {"short int", 2},
                                                             {"signed short", 2},
                                                             {"signed short int", 2},
                                                             {"int16", 2},
                                                             {"int16_t", 2},
                                                             {"ushort", 2},
                                                             {"unsigned short", 2},
                                                             {"unsigned short int", 2},
                                                             {"uint16", 2},
                                                             {"uint16_t", 2},
                                                             {"int", 4},
                                                             {"signed int", 4},
                                                             {"int32", 4},
                                                             {"int32_t", 4},
                                                             {"uint", 4},
                                                             {"unsigned int", 4},
                                                             {"uint32", 4},
                                                             {"uint32_t", 4},
                                                             {"longlong", 8},
                                                             {"long long", 8},
                                                             {"long long int", 8},
                                                             {"signed long long", 8},
                                                             {"signed long long int", 8},
                                                             {"int64", 8},
                                                             {"int64_t", 8},
                                                             {"ulonglong", 8},
                                                             {"unsigned long long", 8},
                                                             {"unsigned long long int", 8},
                                                             {"uint64", 8},
                                                             {"uint64_t", 8},
                                                             {"float", 4},
                                                             {"double", 8},
                                                             {"block", 0}};
  const auto found = bytes.find(lower(trimmed(type)));
  if (found == bytes.end() || found->second == 0)
  {
    throw InvalidInputError("the NRRD type '" + type.substr(0, 40) + "' is not a voxel type");
  }
  return found->second;
}

// "(a,b,c) none (d,e,f)" -> the vectors; "none" entries are skipped.
void checkVectors(const std::string& text, const std::string& what, bool nonZero)
{
  size_t position = 0;
  int vectors = 0;
  const std::string body = trimmed(text);
  if (body.empty())
  {
    throw InvalidInputError("the NRRD " + what + " is empty");
  }
  while (position < body.size())
  {
    while (position < body.size() && std::isspace(static_cast<unsigned char>(body[position])))
    {
      ++position;
    }
    if (body.compare(position, 4, "none") == 0)
    {
      position += 4;
      continue;
    }
    if (position >= body.size())
    {
      break;
    }
    const size_t close = body.find(')', position);
    if (body[position] != '(' || close == std::string::npos)
    {
      throw InvalidInputError("the NRRD " + what + " '" + body.substr(0, 60) + "' is malformed");
    }
    std::string inside = body.substr(position + 1, close - position - 1);
    std::replace(inside.begin(), inside.end(), ',', ' ');
    double norm = 0.0;
    int components = 0;
    for (const std::string& word : words(inside))
    {
      bool ok = false;
      const double value = parseFinite(word, ok);
      if (!ok)
      {
        throw InvalidInputError("the NRRD " + what + " '" + body.substr(0, 60) +
                                "' holds a value that is not a number");
      }
      norm += value * value;
      ++components;
    }
    if (components == 0 || (nonZero && norm == 0.0))
    {
      throw InvalidInputError("the NRRD " + what + " '" + body.substr(0, 60) +
                              "' has an empty or zero-length vector");
    }
    if (nonZero && !plausibleVoxelSize(std::sqrt(norm)))
    {
      throw InvalidInputError("the NRRD " + what + " '" + body.substr(0, 60) +
                              "' give a voxel size of " + std::to_string(std::sqrt(norm)) + "; " +
                              kVoxelSizeRange);
    }
    ++vectors;
    position = close + 1;
  }
  if (vectors == 0)
  {
    throw InvalidInputError("the NRRD " + what + " '" + body.substr(0, 60) + "' holds no vector");
  }
}

void checkNrrd(const std::string& path)
{
  const bool detachedHeader = endsWith(lower(path), ".nhdr");
  const std::string bytes = head(path, 1 << 20);
  if (bytes.rfind("NRRD", 0) != 0)
  {
    throw InvalidInputError("is not a NRRD file (it does not start with 'NRRD')");
  }
  std::map<std::string, std::string> fields;
  size_t position = bytes.find('\n');
  std::uint64_t headerLength = 0;
  bool ended = false;
  while (position != std::string::npos && position + 1 <= bytes.size())
  {
    const size_t start = position + 1;
    const size_t end = bytes.find('\n', start);
    if (end == std::string::npos)
    {
      if (detachedHeader)
      {
        position = bytes.size();
        ended = true;
      }
      break;
    }
    const std::string line = bytes.substr(start, end - start);
    position = end;
    if (trimmed(line).empty())
    {
      headerLength = end + 1;
      ended = true;
      break;
    }
    if (line[0] == '#')
    {
      continue;
    }
    const size_t colon = line.find(":=") != std::string::npos ? std::string::npos : line.find(':');
    if (colon != std::string::npos)
    {
      fields[lower(trimmed(line.substr(0, colon)))] = trimmed(line.substr(colon + 1));
    }
  }
  if (!ended && !detachedHeader)
  {
    throw InvalidInputError("the NRRD header does not end (no empty line before the data)");
  }
  const auto field = [&](const std::string& name) -> std::string
  {
    const auto found = fields.find(name);
    if (found == fields.end())
    {
      throw InvalidInputError("the NRRD header has no '" + name + "' field");
    }
    return found->second;
  };
  bool ok = false;
  const double dimension = parseFinite(field("dimension"), ok);
  if (!ok || dimension < 1 || dimension > 16 || dimension != std::floor(dimension))
  {
    throw InvalidInputError("the NRRD dimension '" + field("dimension") + "' is not 1 to 16");
  }
  const auto sizes = parseSizes(field("sizes"), static_cast<size_t>(dimension), "the NRRD sizes");
  const std::uint64_t needed = voxelBytes(sizes, nrrdTypeBytes(field("type")), "the NRRD sizes");
  if (fields.count("space directions"))
  {
    checkVectors(fields["space directions"], "space directions", true);
  }
  if (fields.count("space origin"))
  {
    checkVectors(fields["space origin"], "space origin", false);
  }
  if (fields.count("spacings"))
  {
    for (const std::string& word : words(fields["spacings"]))
    {
      const double spacing = parseFinite(word, ok);
      if (word != "nan" && word != "NaN" && (!ok || spacing <= 0.0))
      {
        throw InvalidInputError("the NRRD spacings '" + fields["spacings"] +
                                "' are not positive numbers");
      }
      if (word != "nan" && word != "NaN" && !plausibleVoxelSize(spacing))
      {
        throw InvalidInputError("the NRRD spacings '" + fields["spacings"] + "' are implausible; " +
                                kVoxelSizeRange);
      }
    }
  }
  const std::string encoding = lower(field("encoding"));
  const bool gzip = encoding == "gzip" || encoding == "gz";
  if (!gzip && encoding != "raw")
  {
    return; // ascii, hex, bzip2: their readers fail on short data without reading beyond it
  }
  std::string dataPath = path;
  std::uint64_t offset = headerLength;
  const std::string dataFile = fields.count("data file")  ? fields["data file"]
                               : fields.count("datafile") ? fields["datafile"]
                                                          : "";
  if (!dataFile.empty())
  {
    if (dataFile.rfind("LIST", 0) == 0 || dataFile.find('%') != std::string::npos)
    {
      return; // several data files
    }
    fs::path data(dataFile);
    if (data.is_relative())
    {
      data = fs::path(path).parent_path() / data;
    }
    std::error_code error;
    if (!fs::is_regular_file(data, error))
    {
      throw InvalidInputError("the data file '" + data.string() + "' its header names is missing");
    }
    dataPath = data.string();
    offset = 0;
  }
  else if (detachedHeader)
  {
    throw InvalidInputError("the detached NRRD header names no data file");
  }
  if (fields.count("byte skip"))
  {
    const double skip = parseFinite(fields["byte skip"], ok);
    if (!ok || skip < -1)
    {
      throw InvalidInputError("the NRRD byte skip '" + fields["byte skip"] + "' is not a number");
    }
    if (skip == -1 && !gzip)
    {
      offset = fileSize(dataPath) >= needed ? fileSize(dataPath) - needed : 0;
    }
    else if (skip > 0 && !gzip)
    {
      offset += static_cast<std::uint64_t>(skip);
    }
  }
  checkDataLength(dataPath, offset, needed, gzip, sizes, "NRRD");
}

// --------------------------------------------------------------------------------------- NIfTI

std::uint64_t niftiTypeBytes(int datatype)
{
  static const std::map<int, std::uint64_t> bytes = {
      {2, 1},   {4, 2},   {8, 4},    {16, 4},   {32, 8},    {64, 8},    {128, 3},   {256, 1},
      {512, 2}, {768, 4}, {1024, 8}, {1280, 8}, {1536, 16}, {1792, 16}, {2048, 32}, {2304, 4}};
  const auto found = bytes.find(datatype);
  if (found == bytes.end())
  {
    throw InvalidInputError("the NIfTI data type " + std::to_string(datatype) + " is unknown");
  }
  return found->second;
}

template <typename T>
T fieldAt(const std::string& header, size_t offset, bool swap)
{
  T value;
  char raw[sizeof(T)];
  std::memcpy(raw, header.data() + offset, sizeof(T));
  if (swap)
  {
    std::reverse(raw, raw + sizeof(T));
  }
  std::memcpy(&value, raw, sizeof(T));
  return value;
}

// The first bytes of a file, decompressed when it is gzip-compressed.
std::string niftiHeader(const std::string& path, bool compressed)
{
  if (!compressed)
  {
    return head(path, 544);
  }
  std::unique_ptr<std::remove_pointer_t<gzFile>, int (*)(gzFile)> file(gzopen(path.c_str(), "rb"),
                                                                       &gzclose);
  if (!file)
  {
    throw InvalidInputError("cannot be opened (" + systemReason() + ")");
  }
  std::string bytes(544, '\0');
  const int read = gzread(file.get(), bytes.data(), 544);
  if (read < 544)
  {
    // A small file is inflated whole at the first read, its checksum checked on the way.
    int code = Z_OK;
    const char* message = gzerror(file.get(), &code);
    if (code == Z_DATA_ERROR || code == Z_ERRNO)
    {
      std::string reason = message && *message ? message : "a decoding error";
      if (reason.compare(0, path.size() + 2, path + ": ") == 0)
      {
        reason.erase(0, path.size() + 2); // zlib puts the file name first
      }
      throw InvalidInputError("the compressed data are damaged (" + reason + ")");
    }
  }
  bytes.resize(read > 0 ? static_cast<size_t>(read) : 0);
  return bytes;
}

void checkNifti(const std::string& path)
{
  const bool compressed = endsWith(lower(path), ".gz");
  const std::string header = niftiHeader(path, compressed);
  if (header.size() < 348)
  {
    throw InvalidInputError("the NIfTI header is truncated (" + std::to_string(header.size()) +
                            " of 348 bytes)");
  }
  const std::int32_t size = fieldAt<std::int32_t>(header, 0, false);
  const bool swap = size != 348 && size != 540;
  const std::int32_t sizeSwapped = fieldAt<std::int32_t>(header, 0, true);
  const std::int32_t headerSize = swap ? sizeSwapped : size;
  if (headerSize != 348 && headerSize != 540)
  {
    throw InvalidInputError("is not a NIfTI file (its header size is " + std::to_string(size) +
                            ")");
  }
  const bool two = headerSize == 540;
  if (two && header.size() < 540)
  {
    throw InvalidInputError("the NIfTI-2 header is truncated");
  }
  std::vector<std::uint64_t> sizes;
  const auto dimAt = [&](int k) -> std::int64_t
  {
    return two ? fieldAt<std::int64_t>(header, 16 + 8 * k, swap)
               : fieldAt<std::int16_t>(header, 40 + 2 * k, swap);
  };
  const std::int64_t dimensions = dimAt(0);
  if (dimensions < 1 || dimensions > 7)
  {
    throw InvalidInputError("the NIfTI dimension count " + std::to_string(dimensions) +
                            " is not 1 to 7");
  }
  for (int k = 1; k <= dimensions; ++k)
  {
    const std::int64_t extent = dimAt(k);
    if (extent < 1)
    {
      throw InvalidInputError("the NIfTI size of axis " + std::to_string(k) + " is " +
                              std::to_string(extent) + "; sizes are positive");
    }
    sizes.push_back(static_cast<std::uint64_t>(extent));
  }
  for (int k = 1; k <= std::min<std::int64_t>(dimensions, 3); ++k)
  {
    const double spacing =
        two ? fieldAt<double>(header, 104 + 8 * k, swap) : fieldAt<float>(header, 76 + 4 * k, swap);
    if (!plausibleVoxelSize(spacing))
    {
      std::ostringstream value;
      value << spacing;
      throw InvalidInputError("the NIfTI voxel size of axis " + std::to_string(k) + " is " +
                              value.str() + " (pixdim); " + kVoxelSizeRange);
    }
  }
  const int datatype =
      two ? fieldAt<std::int16_t>(header, 12, swap) : fieldAt<std::int16_t>(header, 70, swap);
  const double voxOffset = two ? static_cast<double>(fieldAt<std::int64_t>(header, 168, swap))
                               : fieldAt<float>(header, 108, swap);
  const std::string magic = header.substr(two ? 4 : 344, 3);
  if (magic != "n+1" && magic != "n+2")
  {
    return; // a header of a .hdr/.img pair: its data are elsewhere
  }
  if (!std::isfinite(voxOffset) || voxOffset < headerSize)
  {
    throw InvalidInputError("the NIfTI data offset (vox_offset) is not a number past the header");
  }
  const std::uint64_t needed = voxelBytes(sizes, niftiTypeBytes(datatype), "the NIfTI sizes") +
                               static_cast<std::uint64_t>(voxOffset);
  if (!compressed)
  {
    checkDataLength(path, 0, needed, false, sizes, "NIfTI");
    return;
  }
  checkDataLength(path, 0, needed, true, sizes, "NIfTI");
}

// ---------------------------------------------------------------------------------- MetaImage

std::uint64_t metaTypeBytes(const std::string& type)
{
  static const std::map<std::string, std::uint64_t> bytes = {
      {"MET_CHAR", 1},      {"MET_UCHAR", 1},      {"MET_SHORT", 2}, {"MET_USHORT", 2},
      {"MET_INT", 4},       {"MET_UINT", 4},       {"MET_LONG", 4},  {"MET_ULONG", 4},
      {"MET_LONG_LONG", 8}, {"MET_ULONG_LONG", 8}, {"MET_FLOAT", 4}, {"MET_DOUBLE", 8}};
  const auto found = bytes.find(trimmed(type));
  if (found == bytes.end())
  {
    throw InvalidInputError("the MetaImage ElementType '" + type.substr(0, 40) + "' is unknown");
  }
  return found->second;
}

void checkMetaImage(const std::string& path)
{
  const std::string bytes = head(path, 1 << 16);
  std::map<std::string, std::string> fields;
  size_t position = 0;
  std::uint64_t dataStart = 0;
  bool sawDataFile = false;
  while (position < bytes.size())
  {
    const size_t end = bytes.find('\n', position);
    const std::string line =
        bytes.substr(position, (end == std::string::npos ? bytes.size() : end) - position);
    position = end == std::string::npos ? bytes.size() : end + 1;
    const size_t equals = line.find('=');
    if (equals == std::string::npos)
    {
      if (!trimmed(line).empty())
      {
        throw InvalidInputError("the MetaImage header line '" + line.substr(0, 60) +
                                "' is not 'Key = Value'");
      }
      continue;
    }
    const std::string key = trimmed(line.substr(0, equals));
    fields[key] = trimmed(line.substr(equals + 1));
    if (key == "ElementDataFile")
    {
      dataStart = position;
      sawDataFile = true;
      break;
    }
  }
  if (!sawDataFile)
  {
    throw InvalidInputError("the MetaImage header has no ElementDataFile line (it is truncated)");
  }
  const auto field = [&](const std::string& name) -> std::string
  {
    const auto found = fields.find(name);
    if (found == fields.end())
    {
      throw InvalidInputError("the MetaImage header has no " + name);
    }
    return found->second;
  };
  bool ok = false;
  const double dimensions = parseFinite(field("NDims"), ok);
  if (!ok || dimensions < 1 || dimensions > 10 || dimensions != std::floor(dimensions))
  {
    throw InvalidInputError("the MetaImage NDims '" + field("NDims") + "' is not 1 to 10");
  }
  const auto sizes =
      parseSizes(field("DimSize"), static_cast<size_t>(dimensions), "the MetaImage DimSize");
  for (const char* name : {"ElementSpacing", "ElementSize"})
  {
    if (!fields.count(name))
    {
      continue;
    }
    for (const std::string& word : words(fields[name]))
    {
      const double spacing = parseFinite(word, ok);
      if (!ok || spacing == 0.0)
      {
        throw InvalidInputError(std::string("the MetaImage ") + name + " '" + fields[name] +
                                "' are not non-zero numbers");
      }
      if (!plausibleVoxelSize(spacing))
      {
        throw InvalidInputError(std::string("the MetaImage ") + name + " '" + fields[name] +
                                "' are implausible; " + kVoxelSizeRange);
      }
    }
  }
  if (fields.count("Offset") || fields.count("Position") || fields.count("Origin"))
  {
    for (const char* name : {"Offset", "Position", "Origin"})
    {
      for (const std::string& word : words(fields.count(name) ? fields[name] : ""))
      {
        parseFinite(word, ok);
        if (!ok)
        {
          throw InvalidInputError(std::string("the MetaImage ") + name + " '" + fields[name] +
                                  "' are not numbers");
        }
      }
    }
  }
  double channels = 1.0;
  if (fields.count("ElementNumberOfChannels"))
  {
    channels = parseFinite(fields["ElementNumberOfChannels"], ok);
    if (!ok || channels < 1 || channels > 1024)
    {
      throw InvalidInputError("the MetaImage ElementNumberOfChannels is not a positive count");
    }
  }
  const std::uint64_t needed =
      voxelBytes(sizes, metaTypeBytes(field("ElementType")) * static_cast<std::uint64_t>(channels),
                 "the MetaImage DimSize");
  const bool compressed =
      lower(fields.count("CompressedData") ? fields["CompressedData"] : "") == "true";
  const std::string dataFile = field("ElementDataFile");
  if (dataFile == "LOCAL" || dataFile == "Local" || dataFile == "local")
  {
    checkDataLength(path, dataStart, needed, compressed, sizes, "MetaImage");
    return;
  }
  if (dataFile.rfind("LIST", 0) == 0 || dataFile.find('%') != std::string::npos ||
      words(dataFile).size() > 1)
  {
    return; // one file per slice
  }
  fs::path data(dataFile);
  if (data.is_relative())
  {
    data = fs::path(path).parent_path() / data;
  }
  std::error_code error;
  if (!fs::is_regular_file(data, error))
  {
    throw InvalidInputError("its data file '" + data.string() + "' (ElementDataFile) is missing");
  }
  std::uint64_t offset = 0;
  if (fields.count("HeaderSize"))
  {
    const double skip = parseFinite(fields["HeaderSize"], ok);
    if (!ok || skip < -1)
    {
      throw InvalidInputError("the MetaImage HeaderSize is not a number");
    }
    offset = skip == -1 ? (fileSize(data.string()) >= needed ? fileSize(data.string()) - needed : 0)
                        : static_cast<std::uint64_t>(skip);
  }
  checkDataLength(data.string(), offset, needed, compressed, sizes,
                  "MetaImage ('" + data.filename().string() + "')");
}

} // namespace

std::uint64_t inflatedSize(const std::string& path, std::uint64_t offset, std::uint64_t limit,
                           bool* whole)
{
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"),
                                                       &std::fclose);
  if (!file || std::fseek(file.get(), static_cast<long>(offset), SEEK_SET) != 0)
  {
    throw InvalidInputError("cannot be read (" + systemReason() + ")");
  }
  z_stream stream;
  std::memset(&stream, 0, sizeof(stream));
  // 15 + 32: a zlib or a gzip header, detected. zlib checks each member's checksum (CRC-32 of
  // gzip, Adler-32 of zlib) when it reaches the member's end, so the whole stream is inflated:
  // damage that still decodes is found only there.
  if (inflateInit2(&stream, 15 + 32) != Z_OK)
  {
    throw InvalidInputError("the decompressor could not start");
  }
  std::vector<unsigned char> in(1 << 16), out(1 << 18);
  std::uint64_t total = 0;
  std::uint64_t memberStart = 0; // bytes inflated before the current member
  bool ended = false;            // the last member reached its end and its checksum matched
  std::string damage;
  while (damage.empty())
  {
    stream.avail_in = static_cast<uInt>(std::fread(in.data(), 1, in.size(), file.get()));
    if (stream.avail_in == 0)
    {
      break;
    }
    stream.next_in = in.data();
    while (stream.avail_in > 0)
    {
      stream.next_out = out.data();
      stream.avail_out = static_cast<uInt>(out.size());
      const int status = inflate(&stream, Z_NO_FLUSH);
      total += out.size() - stream.avail_out;
      if (total > 4 * limit + (std::uint64_t{1} << 26))
      {
        damage = "they decompress to far more than the header announces";
        break;
      }
      if (status == Z_STREAM_END)
      {
        // A gzip file may hold several members, one after the other.
        ended = true;
        memberStart = total;
        if (inflateReset(&stream) != Z_OK)
        {
          damage = "the decompressor could not go on";
          break;
        }
      }
      else if (status == Z_OK || status == Z_BUF_ERROR)
      {
        if (total > memberStart)
        {
          ended = false;
        }
      }
      else if (ended && total == memberStart)
      {
        // Bytes after a whole member that are no member: ignored, as gzip ignores them.
        stream.avail_in = 0;
        damage = "-";
        break;
      }
      else
      {
        damage = stream.msg ? stream.msg : "a decoding error";
        break;
      }
    }
  }
  inflateEnd(&stream);
  if (damage == "-")
  {
    damage.clear();
  }
  if (!damage.empty())
  {
    throw InvalidInputError("the compressed data are damaged (" + damage + ", after " +
                            std::to_string(total) + " decompressed bytes)");
  }
  if (whole)
  {
    *whole = ended;
  }
  if (!ended && total >= limit)
  {
    throw InvalidInputError("the compressed data are cut short: they end before their checksum "
                            "(after " +
                            std::to_string(total) + " decompressed bytes)");
  }
  return total;
}

void checkImageFile(const std::string& path)
{
  const std::string name = lower(path);
  if (endsWith(name, ".nrrd") || endsWith(name, ".nhdr"))
  {
    checkNrrd(path);
  }
  else if (endsWith(name, ".nii") || endsWith(name, ".nii.gz"))
  {
    checkNifti(path);
  }
  else if (endsWith(name, ".mha") || endsWith(name, ".mhd"))
  {
    checkMetaImage(path);
  }
}

} // namespace tubular::detail
