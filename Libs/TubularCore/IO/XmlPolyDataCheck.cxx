#include "IO/XmlPolyDataCheck.h"

#include "Core/Errors.h"
#include "IO/ByteCursor.h"
#include "IO/VtkErrorCollector.h"

#include <vtkNew.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLDataParser.h>

#include <cstring>
#include <istream>
#include <map>
#include <optional>
#include <streambuf>
#include <vector>

namespace tubular::detail
{

namespace
{

std::string attribute(vtkXMLDataElement* element, const char* name)
{
  const char* value = element->GetAttribute(name);
  return value ? value : "";
}

std::uint64_t countAttribute(vtkXMLDataElement* element, const char* name, std::uint64_t fallback,
                             const std::string& where)
{
  const std::string value = attribute(element, name);
  return value.empty() ? fallback : parseCount(value, where + " " + name);
}

int wordSize(const std::string& type)
{
  static const std::map<std::string, int> sizes = {
      {"Int8", 1},  {"UInt8", 1},  {"Int16", 2},   {"UInt16", 2},  {"Int32", 4},  {"UInt32", 4},
      {"Int64", 8}, {"UInt64", 8}, {"Float32", 4}, {"Float64", 8}, {"String", 0}, {"Bit", 0}};
  const auto found = sizes.find(type);
  if (found == sizes.end())
  {
    throw InvalidInputError("a data array has the unknown type '" + type.substr(0, 40) + "'");
  }
  return found->second;
}

int base64Value(char c)
{
  if (c >= 'A' && c <= 'Z')
  {
    return c - 'A';
  }
  if (c >= 'a' && c <= 'z')
  {
    return c - 'a' + 26;
  }
  if (c >= '0' && c <= '9')
  {
    return c - '0' + 52;
  }
  return c == '+' ? 62 : c == '/' ? 63 : -1;
}

// Base64 text from a position of a buffer: blocks of four characters, whitespace ignored.
class Base64Reader
{
public:
  Base64Reader(const std::string& bytes, size_t position) : bytes_(bytes), position_(position) {}

  // Decodes `count` bytes of one padded base64 block (its padding consumed); false when the
  // text ends or is not base64.
  bool decode(size_t count, std::string& out)
  {
    out.clear();
    const size_t characters = (count + 2) / 3 * 4;
    std::vector<int> values;
    while (values.size() < characters)
    {
      if (position_ >= bytes_.size())
      {
        return false;
      }
      const char c = bytes_[position_++];
      if (ByteCursor::isSpace(c))
      {
        continue;
      }
      values.push_back(c == '=' ? 0 : base64Value(c));
      if (values.back() < 0)
      {
        return false;
      }
    }
    for (size_t k = 0; k + 3 < values.size(); k += 4)
    {
      const unsigned v =
          (values[k] << 18) | (values[k + 1] << 12) | (values[k + 2] << 6) | values[k + 3];
      out += static_cast<char>((v >> 16) & 0xff);
      out += static_cast<char>((v >> 8) & 0xff);
      out += static_cast<char>(v & 0xff);
    }
    out.resize(count);
    return true;
  }

  // The number of bytes the base64 characters left up to `stop` (or the end) can hold, counted
  // only as far as `enough` of them.
  std::uint64_t decodableBytes(char stop, std::uint64_t enough) const
  {
    std::uint64_t characters = 0;
    const std::uint64_t wanted = enough / 3 * 4 + 8;
    for (size_t k = position_; k < bytes_.size() && bytes_[k] != stop && characters < wanted; ++k)
    {
      characters += base64Value(bytes_[k]) >= 0 ? 1 : 0;
    }
    return characters * 3 / 4;
  }

  size_t position() const { return position_; }

private:
  const std::string& bytes_;
  size_t position_;
};

// The bytes of a file as a read-only stream, without copying them.
class MemoryBuffer : public std::streambuf
{
public:
  explicit MemoryBuffer(const std::string& bytes)
  {
    char* begin = const_cast<char*>(bytes.data());
    setg(begin, begin, begin + bytes.size());
  }

protected:
  pos_type seekoff(off_type offset, std::ios_base::seekdir direction,
                   std::ios_base::openmode which) override
  {
    if (!(which & std::ios_base::in))
    {
      return pos_type(off_type(-1));
    }
    const off_type base = direction == std::ios_base::beg   ? 0
                          : direction == std::ios_base::cur ? gptr() - eback()
                                                            : egptr() - eback();
    const off_type target = base + offset;
    if (target < 0 || target > egptr() - eback())
    {
      return pos_type(off_type(-1));
    }
    setg(eback(), eback() + target, egptr());
    return pos_type(target);
  }
  pos_type seekpos(pos_type position, std::ios_base::openmode which) override
  {
    return seekoff(off_type(position), std::ios_base::beg, which);
  }
};

struct FileLayout
{
  bool littleEndian = true;
  int headerSize = 4; // UInt32 or UInt64 header words
  std::string compressor;
  double maximumRatio = 1.0;
  std::optional<size_t> appendedStart;
  bool appendedBase64 = false;
};

// Where the inline data of each array element starts: after the '>' of its start tag. The
// parser keeps these positions to itself, so the tags are found again in document order.
std::map<vtkXMLDataElement*, size_t> inlineDataPositions(vtkXMLDataElement* root,
                                                         const std::string& bytes, size_t end)
{
  std::vector<vtkXMLDataElement*> arrays;
  std::vector<vtkXMLDataElement*> stack = {root};
  while (!stack.empty())
  {
    vtkXMLDataElement* element = stack.back();
    stack.pop_back();
    const std::string name = element->GetName();
    if (name == "DataArray" || name == "Array")
    {
      arrays.push_back(element);
    }
    for (int i = element->GetNumberOfNestedElements() - 1; i >= 0; --i)
    {
      stack.push_back(element->GetNestedElement(i));
    }
  }
  std::vector<size_t> tags;
  for (size_t at = bytes.find('<'); at != std::string::npos && at < end;
       at = bytes.find('<', at + 1))
  {
    for (const char* name : {"<DataArray", "<Array"})
    {
      const size_t length = std::strlen(name);
      if (bytes.compare(at, length, name) == 0 && at + length < bytes.size() &&
          (ByteCursor::isSpace(bytes[at + length]) || bytes[at + length] == '>' ||
           bytes[at + length] == '/'))
      {
        const size_t close = bytes.find('>', at);
        tags.push_back(close == std::string::npos ? bytes.size() : close + 1);
      }
    }
  }
  if (tags.size() != arrays.size())
  {
    throw InvalidInputError(
        "is not a well-formed VTK XML file (its data arrays cannot be located)");
  }
  std::map<vtkXMLDataElement*, size_t> positions;
  for (size_t k = 0; k < arrays.size(); ++k)
  {
    positions[arrays[k]] = tags[k];
  }
  return positions;
}

class Checker
{
public:
  Checker(const std::string& bytes, FileLayout layout,
          std::map<vtkXMLDataElement*, size_t> inlinePositions)
      : bytes_(bytes), layout_(layout), inline_(std::move(inlinePositions))
  {
  }

  // Checks one array. `values` is the number of words it must hold (none: unknown, e.g. the
  // connectivity or a string array); `alternative` a second acceptable count (offsets).
  void checkArray(vtkXMLDataElement* array, std::optional<std::uint64_t> values,
                  const std::string& where, std::optional<std::uint64_t> alternative = {})
  {
    const std::string type = attribute(array, "type");
    const int size = wordSize(type);
    const std::string name = attribute(array, "Name");
    const std::string what = where + " array '" + name + "'";
    std::optional<std::uint64_t> bytes, otherBytes;
    if (values && size > 0)
    {
      bytes = checkedProduct(*values, size, what);
    }
    if (alternative && size > 0)
    {
      otherBytes = checkedProduct(*alternative, size, what);
    }
    const std::string format = attribute(array, "format");
    if (format == "appended")
    {
      if (!layout_.appendedStart)
      {
        throw InvalidInputError(what + " is appended but the file has no appended data");
      }
      const std::uint64_t offset = parseCount(attribute(array, "offset"), what + " offset");
      if (offset >= bytes_.size() - *layout_.appendedStart)
      {
        throw InvalidInputError(what + " starts beyond the end of the file (it is truncated)");
      }
      const size_t start = *layout_.appendedStart + static_cast<size_t>(offset);
      checkEncoded(start, !layout_.appendedBase64, bytes, otherBytes, what);
    }
    else if (format == "binary")
    {
      checkEncoded(inline_.at(array), false, bytes, otherBytes, what);
    }
    else if (format == "ascii")
    {
      if (bytes && size > 0)
      {
        const size_t start = inline_.at(array);
        const size_t stop = bytes_.find('<', start);
        const std::uint64_t length = (stop == std::string::npos ? bytes_.size() : stop) - start;
        if (*values > length / 2 + 1)
        {
          throw InvalidInputError(what + " announces " + std::to_string(*values) +
                                  " values but holds at most " + std::to_string(length / 2 + 1));
        }
      }
    }
    else
    {
      throw InvalidInputError(what + " has the unknown format '" + format.substr(0, 40) + "'");
    }
  }

private:
  std::uint64_t word(const std::string& raw, size_t index) const
  {
    std::uint64_t value = 0;
    for (int k = 0; k < layout_.headerSize; ++k)
    {
      const int byte = layout_.littleEndian ? layout_.headerSize - 1 - k : k;
      value = (value << 8) | static_cast<unsigned char>(raw[index * layout_.headerSize + byte]);
    }
    return value;
  }

  // The header (and the room for the data) of an array at `start`: raw bytes or base64 text.
  void checkEncoded(size_t start, bool raw, std::optional<std::uint64_t> bytes,
                    std::optional<std::uint64_t> otherBytes, const std::string& what)
  {
    const int hs = layout_.headerSize;
    std::string header;
    std::uint64_t room = 0; // bytes available for the data after the header
    const auto truncated = [&]()
    { return InvalidInputError(what + ": its data header is cut off (the file is truncated)"); };
    Base64Reader text(bytes_, start);
    const auto readHeader = [&](size_t count)
    {
      if (raw)
      {
        if (start + count > bytes_.size())
        {
          throw truncated();
        }
        header = bytes_.substr(start, count);
        room = bytes_.size() - start - count;
      }
      else if (!text.decode(count, header))
      {
        throw truncated();
      }
    };
    std::uint64_t declared = 0;
    std::uint64_t stored = 0; // bytes the data occupy in the file
    if (layout_.compressor.empty())
    {
      readHeader(hs);
      declared = word(header, 0);
      stored = declared;
      if (!raw)
      {
        // Uncompressed inline or base64 data are encoded together with their header.
        room = Base64Reader(bytes_, start).decodableBytes('<', stored + hs);
        room = room >= static_cast<std::uint64_t>(hs) ? room - hs : 0;
      }
    }
    else
    {
      Base64Reader probe(bytes_, start);
      std::string first;
      if (raw)
      {
        if (start + hs > bytes_.size())
        {
          throw truncated();
        }
        first = bytes_.substr(start, hs);
      }
      else if (!probe.decode(hs, first))
      {
        throw truncated();
      }
      const std::uint64_t blocks = word(first, 0);
      if (blocks > (bytes_.size() - start) / hs)
      {
        throw InvalidInputError(what + " claims " + std::to_string(blocks) +
                                " compressed blocks, more than the file can hold");
      }
      readHeader(checkedProduct(3 + blocks, hs, what));
      const std::uint64_t blockSize = word(header, 1), lastSize = word(header, 2);
      if (blocks > 0)
      {
        declared = checkedProduct(blocks - 1, blockSize, what) + (lastSize ? lastSize : blockSize);
      }
      for (std::uint64_t b = 0; b < blocks; ++b)
      {
        stored += word(header, static_cast<size_t>(3 + b));
      }
      if (!raw)
      {
        room = text.decodableBytes('<', stored);
      }
      if (static_cast<double>(declared) > layout_.maximumRatio * static_cast<double>(stored) + 64)
      {
        throw InvalidInputError(what + " claims " + std::to_string(declared) + " bytes from " +
                                std::to_string(stored) +
                                " compressed bytes, more than its compressor can produce");
      }
    }
    if ((bytes || otherBytes) && declared != bytes.value_or(~0ull) &&
        declared != otherBytes.value_or(~0ull))
    {
      throw InvalidInputError(what + " holds " + std::to_string(declared) + " bytes where " +
                              std::to_string(bytes.value_or(*otherBytes)) +
                              " are announced (the counts of the file disagree)");
    }
    if (stored > room)
    {
      throw InvalidInputError("the file is truncated: " + what + " needs " +
                              std::to_string(stored) + " bytes but only " + std::to_string(room) +
                              " are left");
    }
  }

  const std::string& bytes_;
  FileLayout layout_;
  std::map<vtkXMLDataElement*, size_t> inline_;
};

FileLayout layoutOf(vtkXMLDataElement* root, vtkXMLDataParser* parser, const std::string& bytes)
{
  FileLayout layout;
  const std::string order = attribute(root, "byte_order");
  if (!order.empty() && order != "LittleEndian" && order != "BigEndian")
  {
    throw InvalidInputError("unknown byte_order '" + order.substr(0, 40) + "'");
  }
  layout.littleEndian = order != "BigEndian";
  const std::string headerType = attribute(root, "header_type");
  if (!headerType.empty() && headerType != "UInt32" && headerType != "UInt64")
  {
    throw InvalidInputError("unknown header_type '" + headerType.substr(0, 40) + "'");
  }
  layout.headerSize = headerType == "UInt64" ? 8 : 4;
  layout.compressor = attribute(root, "compressor");
  static const std::map<std::string, double> ratios = {{"vtkZLibDataCompressor", 1032.0},
                                                       {"vtkLZ4DataCompressor", 256.0},
                                                       {"vtkLZMADataCompressor", 1.0e5}};
  if (!layout.compressor.empty())
  {
    const auto found = ratios.find(layout.compressor);
    if (found == ratios.end())
    {
      throw InvalidInputError("unknown compressor '" + layout.compressor.substr(0, 60) + "'");
    }
    layout.maximumRatio = found->second;
  }
  for (int i = 0; i < root->GetNumberOfNestedElements(); ++i)
  {
    vtkXMLDataElement* element = root->GetNestedElement(i);
    if (std::string(element->GetName()) == "AppendedData")
    {
      const vtkTypeInt64 position = parser->GetAppendedDataPosition();
      if (position <= 0 || static_cast<size_t>(position) > bytes.size())
      {
        throw InvalidInputError("the appended data section is cut off (the file is truncated)");
      }
      layout.appendedStart = static_cast<size_t>(position);
      layout.appendedBase64 = attribute(element, "encoding") == "base64";
    }
  }
  return layout;
}

void checkFieldData(vtkXMLDataElement* fields, Checker& checker, const std::string& where)
{
  for (int i = 0; i < fields->GetNumberOfNestedElements(); ++i)
  {
    vtkXMLDataElement* array = fields->GetNestedElement(i);
    const std::string what = where + " field data";
    const std::uint64_t tuples = countAttribute(array, "NumberOfTuples", 0, what);
    const std::uint64_t components = countAttribute(array, "NumberOfComponents", 1, what);
    checker.checkArray(array, checkedProduct(tuples, components, what), what);
  }
}

void checkPiece(vtkXMLDataElement* piece, Checker& checker, int index)
{
  const std::string where = "piece " + std::to_string(index);
  const std::uint64_t points = countAttribute(piece, "NumberOfPoints", 0, where);
  std::uint64_t cells = 0;
  std::map<std::string, std::uint64_t> cellCounts;
  for (const char* section : {"Verts", "Lines", "Strips", "Polys"})
  {
    cellCounts[section] =
        countAttribute(piece, (std::string("NumberOf") + section).c_str(), 0, where);
    cells += cellCounts[section];
  }
  for (int i = 0; i < piece->GetNumberOfNestedElements(); ++i)
  {
    vtkXMLDataElement* section = piece->GetNestedElement(i);
    const std::string name = section->GetName();
    for (int k = 0; k < section->GetNumberOfNestedElements(); ++k)
    {
      vtkXMLDataElement* array = section->GetNestedElement(k);
      if (std::string(array->GetName()) != "DataArray")
      {
        continue;
      }
      const std::string what = where + " " + name;
      const std::uint64_t components = countAttribute(array, "NumberOfComponents", 1, what);
      if (name == "Points" || name == "PointData")
      {
        if (name == "Points" && components != 3)
        {
          throw InvalidInputError(what + " have " + std::to_string(components) +
                                  " components; points have 3");
        }
        checker.checkArray(array, checkedProduct(points, components, what), what);
      }
      else if (name == "CellData")
      {
        checker.checkArray(array, checkedProduct(cells, components, what), what);
      }
      else if (cellCounts.count(name))
      {
        if (attribute(array, "Name") == "offsets")
        {
          checker.checkArray(array, cellCounts[name], what, cellCounts[name] + 1);
        }
        else
        {
          checker.checkArray(array, std::nullopt, what);
        }
      }
    }
  }
}

} // namespace

void checkXmlPolyData(const std::string& bytes)
{
  MemoryBuffer buffer(bytes);
  std::istream stream(&buffer);
  vtkNew<vtkXMLDataParser> parser;
  parser->SetStream(&stream);
  VtkErrorCollector errors(parser);
  if (!parser->Parse() || !parser->GetRootElement())
  {
    throw InvalidInputError("is not a well-formed VTK XML file" +
                            (errors.failed() ? " (" + errors.message() + ")" : std::string()));
  }
  vtkXMLDataElement* root = parser->GetRootElement();
  if (std::string(root->GetName()) != "VTKFile")
  {
    throw InvalidInputError("is not a VTK XML file (its root element is not VTKFile)");
  }
  if (attribute(root, "type") != "PolyData")
  {
    throw InvalidInputError("holds VTK XML " + attribute(root, "type").substr(0, 40) +
                            "; a surface (PolyData) is needed");
  }
  const FileLayout layout = layoutOf(root, parser, bytes);
  Checker checker(bytes, layout,
                  inlineDataPositions(root, bytes, layout.appendedStart.value_or(bytes.size())));
  vtkXMLDataElement* polyData = root->FindNestedElementWithName("PolyData");
  if (!polyData)
  {
    throw InvalidInputError("has no PolyData element");
  }
  int pieces = 0;
  for (int i = 0; i < polyData->GetNumberOfNestedElements(); ++i)
  {
    vtkXMLDataElement* element = polyData->GetNestedElement(i);
    const std::string name = element->GetName();
    if (name == "Piece")
    {
      checkPiece(element, checker, pieces++);
    }
    else if (name == "FieldData")
    {
      checkFieldData(element, checker, "the");
    }
  }
  if (pieces == 0)
  {
    throw InvalidInputError("has no Piece (no points or cells)");
  }
}

} // namespace tubular::detail
