#include "IO/LegacyVtkFormat.h"

#include "Core/Errors.h"
#include "IO/ByteCursor.h"

#include <vtkBitArray.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkIdTypeArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>
#include <vtkTypeInt64Array.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <map>

namespace tubular::detail
{

namespace
{

std::string lower(std::string text)
{
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

struct ValueType
{
  int vtkType;
  int fileBytes; // bytes of one value in a binary file (0: bits)
};

// The type words of the legacy format; vtkIdType is stored as 32-bit integers.
ValueType valueType(const std::string& word)
{
  static const std::map<std::string, ValueType> types = {
      {"bit", {VTK_BIT, 0}},
      {"char", {VTK_CHAR, 1}},
      {"signed_char", {VTK_SIGNED_CHAR, 1}},
      {"unsigned_char", {VTK_UNSIGNED_CHAR, 1}},
      {"short", {VTK_SHORT, 2}},
      {"unsigned_short", {VTK_UNSIGNED_SHORT, 2}},
      {"int", {VTK_INT, 4}},
      {"unsigned_int", {VTK_UNSIGNED_INT, 4}},
      {"long", {VTK_LONG, 8}},
      {"unsigned_long", {VTK_UNSIGNED_LONG, 8}},
      {"long_long", {VTK_LONG_LONG, 8}},
      {"unsigned_long_long", {VTK_UNSIGNED_LONG_LONG, 8}},
      {"float", {VTK_FLOAT, 4}},
      {"double", {VTK_DOUBLE, 8}},
      {"vtkidtype", {VTK_ID_TYPE, 4}},
      {"vtktypeint8", {VTK_TYPE_INT8, 1}},
      {"vtktypeuint8", {VTK_TYPE_UINT8, 1}},
      {"vtktypeint16", {VTK_TYPE_INT16, 2}},
      {"vtktypeuint16", {VTK_TYPE_UINT16, 2}},
      {"vtktypeint32", {VTK_TYPE_INT32, 4}},
      {"vtktypeuint32", {VTK_TYPE_UINT32, 4}},
      {"vtktypeint64", {VTK_TYPE_INT64, 8}},
      {"vtktypeuint64", {VTK_TYPE_UINT64, 8}},
      {"vtktypefloat32", {VTK_TYPE_FLOAT32, 4}},
      {"vtktypefloat64", {VTK_TYPE_FLOAT64, 8}},
  };
  const auto found = types.find(lower(word));
  if (found == types.end())
  {
    throw InvalidInputError("unknown data type '" + word.substr(0, 40) + "'");
  }
  return found->second;
}

// "%20" -> " " (the legacy writer encodes spaces and special characters in names and strings).
std::string decoded(const std::string& text)
{
  std::string result;
  result.reserve(text.size());
  for (size_t i = 0; i < text.size(); ++i)
  {
    if (text[i] == '%' && i + 2 < text.size() &&
        std::isxdigit(static_cast<unsigned char>(text[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(text[i + 2])))
    {
      result += static_cast<char>(std::strtol(text.substr(i + 1, 2).c_str(), nullptr, 16));
      i += 2;
    }
    else
    {
      result += text[i];
    }
  }
  return result;
}

class LegacyParser
{
public:
  LegacyParser(const std::string& bytes) : in_(bytes) {}

  vtkSmartPointer<vtkPolyData> parse(LegacyVtkHeader* header)
  {
    readHeader(header);
    auto output = vtkSmartPointer<vtkPolyData>::New();
    vtkIdType pointCount = -1;
    vtkFieldData* attributes = nullptr; // point or cell data being read
    vtkIdType attributeCount = 0;
    while (true)
    {
      const std::string keyword = lower(in_.word());
      if (keyword.empty())
      {
        break;
      }
      if (keyword == "field")
      {
        if (attributes)
        {
          readField(attributes, attributeCount);
        }
        else
        {
          readField(output->GetFieldData(), -1);
        }
      }
      else if (keyword == "points")
      {
        pointCount = readPoints(output);
      }
      else if (keyword == "vertices" || keyword == "lines" || keyword == "polygons" ||
               keyword == "triangle_strips")
      {
        vtkSmartPointer<vtkCellArray> cells = readCells(keyword);
        if (keyword == "vertices")
        {
          output->SetVerts(cells);
        }
        else if (keyword == "lines")
        {
          output->SetLines(cells);
        }
        else if (keyword == "polygons")
        {
          output->SetPolys(cells);
        }
        else
        {
          output->SetStrips(cells);
        }
      }
      else if (keyword == "point_data" || keyword == "cell_data")
      {
        attributeCount =
            static_cast<vtkIdType>(parseCount(in_.word(), "the " + keyword + " count"));
        if (keyword == "point_data")
        {
          attributes = output->GetPointData();
          if (attributeCount != std::max<vtkIdType>(pointCount, 0))
          {
            throw InvalidInputError("POINT_DATA announces " + std::to_string(attributeCount) +
                                    " values for " +
                                    std::to_string(std::max<vtkIdType>(pointCount, 0)) + " points");
          }
        }
        else
        {
          attributes = output->GetCellData();
          const vtkIdType cells = output->GetNumberOfVerts() + output->GetNumberOfLines() +
                                  output->GetNumberOfPolys() + output->GetNumberOfStrips();
          if (attributeCount != cells)
          {
            throw InvalidInputError("CELL_DATA announces " + std::to_string(attributeCount) +
                                    " values for " + std::to_string(cells) + " cells");
          }
        }
      }
      else if (keyword == "metadata")
      {
        skipMetadata();
      }
      else if (attributes && readAttribute(keyword, attributes, attributeCount))
      {
        continue;
      }
      else
      {
        throw InvalidInputError("unexpected keyword '" + keyword.substr(0, 40) + "'" +
                                (attributes ? "" : " before any POINT_DATA or CELL_DATA"));
      }
    }
    if (pointCount < 0)
    {
      throw InvalidInputError("the file holds no POINTS");
    }
    return output;
  }

private:
  void readHeader(LegacyVtkHeader* header)
  {
    const std::string first = in_.line();
    if (first.rfind("# vtk DataFile Version", 0) != 0)
    {
      throw InvalidInputError("is not a VTK legacy file (it does not start with "
                              "'# vtk DataFile Version')");
    }
    const std::string version = first.substr(std::string("# vtk DataFile Version").size());
    header->majorVersion = std::atoi(version.c_str());
    header->title = in_.line();
    const std::string mode = lower(in_.word());
    if (mode != "ascii" && mode != "binary")
    {
      throw InvalidInputError("the third line must say ASCII or BINARY, not '" +
                              mode.substr(0, 40) + "'");
    }
    binary_ = mode == "binary";
    const std::string dataset = lower(in_.word());
    const std::string kind = lower(in_.word());
    if (dataset != "dataset")
    {
      throw InvalidInputError("expected DATASET after the file type, found '" +
                              dataset.substr(0, 40) + "'");
    }
    if (kind != "polydata")
    {
      throw InvalidInputError("holds a " + kind.substr(0, 40) +
                              " dataset; a surface (POLYDATA) is needed");
    }
  }

  // The end of a header line before binary data.
  void endHeaderLine()
  {
    if (binary_)
    {
      in_.line();
    }
  }

  // Reads `count` values of `type`, in the file's binary or ASCII form, into a new array with
  // `components` components.
  vtkSmartPointer<vtkAbstractArray> readValues(const std::string& typeWord, vtkIdType tuples,
                                               int components, const std::string& what)
  {
    if (lower(typeWord) == "string" || lower(typeWord) == "utf8_string")
    {
      return readStrings(checkedProduct(static_cast<std::uint64_t>(tuples), components, what),
                         components, what);
    }
    const ValueType type = valueType(typeWord);
    const std::uint64_t count =
        checkedProduct(static_cast<std::uint64_t>(tuples), components, what);
    endHeaderLine();
    if (binary_)
    {
      in_.require(type.fileBytes ? checkedProduct(count, type.fileBytes, what) : (count + 7) / 8,
                  what);
    }
    else if (count > in_.remaining() / 2 + 1)
    {
      throw InvalidInputError("the file is truncated: " + what + " needs " + std::to_string(count) +
                              " numbers but only " + std::to_string(in_.remaining()) +
                              " bytes are left");
    }
    vtkSmartPointer<vtkDataArray> array;
    array.TakeReference(vtkDataArray::CreateDataArray(type.vtkType));
    array->SetNumberOfComponents(components);
    array->SetNumberOfTuples(tuples);
    if (binary_)
    {
      if (type.vtkType == VTK_BIT)
      {
        const auto* bits = reinterpret_cast<const unsigned char*>(in_.take((count + 7) / 8, what));
        auto* bitArray = vtkBitArray::SafeDownCast(array);
        for (std::uint64_t i = 0; i < count; ++i)
        {
          bitArray->SetValue(static_cast<vtkIdType>(i), (bits[i / 8] >> (7 - i % 8)) & 1);
        }
      }
      else
      {
        const char* data = in_.take(count * type.fileBytes, what);
        storeBigEndian(array, data, count, type);
      }
    }
    else
    {
      for (std::uint64_t i = 0; i < count; ++i)
      {
        const std::string token = in_.word();
        char* end = nullptr;
        const double value = std::strtod(token.c_str(), &end);
        if (token.empty() || *end)
        {
          throw InvalidInputError(
              token.empty() ? "the file is truncated: " + what + " ends after " +
                                  std::to_string(i) + " of " + std::to_string(count) + " values"
                            : what + " holds '" + token.substr(0, 40) + "' where a number belongs");
        }
        array->SetComponent(static_cast<vtkIdType>(i / components),
                            static_cast<int>(i % components), value);
      }
    }
    return array;
  }

  static void storeBigEndian(vtkDataArray* array, const char* data, std::uint64_t count,
                             ValueType type)
  {
    const int size = type.fileBytes;
    if (type.vtkType == VTK_ID_TYPE)
    {
      auto* ids = vtkIdTypeArray::SafeDownCast(array);
      for (std::uint64_t i = 0; i < count; ++i)
      {
        std::int32_t value;
        copySwapped(data + 4 * i, &value, 4);
        ids->SetValue(static_cast<vtkIdType>(i), value);
      }
      return;
    }
    auto* target = static_cast<char*>(array->GetVoidPointer(0));
    for (std::uint64_t i = 0; i < count; ++i)
    {
      copySwapped(data + size * i, target + size * i, size);
    }
  }

  static void copySwapped(const char* from, void* to, int size)
  {
    auto* out = static_cast<char*>(to);
    for (int k = 0; k < size; ++k)
    {
      out[k] = from[size - 1 - k];
    }
  }

  vtkSmartPointer<vtkAbstractArray> readStrings(std::uint64_t count, int components,
                                                const std::string& what)
  {
    in_.line(); // the rest of the header line
    if (count > in_.remaining() + 1)
    {
      throw InvalidInputError("the file is truncated: " + what + " needs " + std::to_string(count) +
                              " strings but only " + std::to_string(in_.remaining()) +
                              " bytes are left");
    }
    auto strings = vtkSmartPointer<vtkStringArray>::New();
    strings->SetNumberOfComponents(components);
    strings->SetNumberOfValues(static_cast<vtkIdType>(count));
    for (std::uint64_t i = 0; i < count; ++i)
    {
      if (binary_)
      {
        strings->SetValue(static_cast<vtkIdType>(i), binaryString(what));
      }
      else
      {
        if (in_.atEnd())
        {
          throw InvalidInputError("the file is truncated: " + what + " ends after " +
                                  std::to_string(i) + " of " + std::to_string(count) + " strings");
        }
        strings->SetValue(static_cast<vtkIdType>(i), decoded(in_.line()));
      }
    }
    return strings;
  }

  // A binary string: its length in 1, 2, 4 or 8 big-endian bytes (the top two bits of the first
  // byte say which), then its characters.
  std::string binaryString(const std::string& what)
  {
    const auto first = static_cast<unsigned char>(*in_.take(1, what));
    const int tag = first >> 6;
    const int extra = tag == 3 ? 0 : tag == 2 ? 1 : tag == 1 ? 3 : 7;
    std::uint64_t length = tag == 0 ? 0 : first & 0x3f;
    const auto* rest = reinterpret_cast<const unsigned char*>(in_.take(extra, what));
    for (int k = 0; k < extra; ++k)
    {
      length = (length << 8) | rest[k];
    }
    const char* text = in_.take(length, what);
    return std::string(text, static_cast<size_t>(length));
  }

  vtkIdType readPoints(vtkPolyData* output)
  {
    const auto count = static_cast<vtkIdType>(parseCount(in_.word(), "the POINTS count"));
    const std::string type = in_.word();
    vtkSmartPointer<vtkAbstractArray> values = readValues(type, count, 3, "POINTS");
    auto* data = vtkDataArray::SafeDownCast(values);
    if (!data || data->GetDataType() == VTK_BIT)
    {
      throw InvalidInputError("POINTS of type '" + type + "' are not coordinates");
    }
    vtkNew<vtkPoints> points;
    if (data->GetDataType() == VTK_FLOAT || data->GetDataType() == VTK_DOUBLE)
    {
      points->SetData(data);
    }
    else
    {
      points->SetDataTypeToDouble();
      points->SetNumberOfPoints(count);
      for (vtkIdType i = 0; i < count; ++i)
      {
        points->SetPoint(i, data->GetTuple3(i));
      }
    }
    output->SetPoints(points);
    return count;
  }

  vtkSmartPointer<vtkCellArray> readCells(const std::string& keyword)
  {
    const std::string what = "the " + keyword + " section";
    const std::uint64_t first = parseCount(in_.word(), "the " + keyword + " count");
    const std::uint64_t second = parseCount(in_.word(), "the " + keyword + " size");
    auto cells = vtkSmartPointer<vtkCellArray>::New();
    if (in_.nextWordIs("offsets"))
    {
      in_.word();
      // Version 5 layout: OFFSETS (first values) then CONNECTIVITY (second values).
      auto offsets = readIdArray(in_.word(), first, what + " offsets");
      if (lower(in_.word()) != "connectivity")
      {
        throw InvalidInputError(what + " has OFFSETS but no CONNECTIVITY");
      }
      auto connectivity = readIdArray(in_.word(), second, what + " connectivity");
      checkOffsets(offsets, second, what);
      cells->SetData(offsets, connectivity);
      return cells;
    }
    // Counted layout: `second` integers, each cell its point count then its point ids.
    if (first > second)
    {
      throw InvalidInputError(what + " announces " + std::to_string(first) + " cells in " +
                              std::to_string(second) + " integers");
    }
    if (binary_)
    {
      in_.line();
      in_.require(second * 4, what);
    }
    else if (second > in_.remaining() / 2 + 1)
    {
      throw InvalidInputError("the file is truncated: " + what + " needs " +
                              std::to_string(second) + " integers but only " +
                              std::to_string(in_.remaining()) + " bytes are left");
    }
    vtkNew<vtkTypeInt64Array> offsets, connectivity;
    offsets->SetNumberOfValues(static_cast<vtkIdType>(first + 1));
    connectivity->Allocate(static_cast<vtkIdType>(second - first));
    std::uint64_t used = 0;
    offsets->SetValue(0, 0);
    for (std::uint64_t c = 0; c < first; ++c)
    {
      const std::int64_t size = nextInteger(what);
      ++used;
      if (size < 0 || used + static_cast<std::uint64_t>(size) > second)
      {
        throw InvalidInputError(what + " is inconsistent: cell " + std::to_string(c) + " claims " +
                                std::to_string(size) +
                                " points, more than its size "
                                "allows");
      }
      for (std::int64_t k = 0; k < size; ++k)
      {
        connectivity->InsertNextValue(nextInteger(what));
      }
      used += static_cast<std::uint64_t>(size);
      offsets->SetValue(static_cast<vtkIdType>(c + 1), connectivity->GetNumberOfValues());
    }
    if (used != second)
    {
      throw InvalidInputError(what + " announces " + std::to_string(second) + " integers but its " +
                              std::to_string(first) + " cells use " + std::to_string(used));
    }
    cells->SetData(offsets, connectivity);
    return cells;
  }

  std::int64_t nextInteger(const std::string& what)
  {
    if (binary_)
    {
      std::int32_t value;
      copySwapped(in_.take(4, what), &value, 4);
      return value;
    }
    const std::string token = in_.word();
    char* end = nullptr;
    const long long value = std::strtoll(token.c_str(), &end, 10);
    if (token.empty() || *end)
    {
      throw InvalidInputError(token.empty() ? "the file is truncated in " + what
                                            : what + " holds '" + token.substr(0, 40) +
                                                  "' where an integer belongs");
    }
    return value;
  }

  vtkSmartPointer<vtkTypeInt64Array> readIdArray(const std::string& type, std::uint64_t count,
                                                 const std::string& what)
  {
    vtkSmartPointer<vtkAbstractArray> values =
        readValues(type, static_cast<vtkIdType>(count), 1, what);
    auto* data = vtkDataArray::SafeDownCast(values);
    if (!data || data->GetDataType() == VTK_FLOAT || data->GetDataType() == VTK_DOUBLE ||
        data->GetDataType() == VTK_BIT)
    {
      throw InvalidInputError(what + " must be integers, not '" + type + "'");
    }
    auto ids = vtkSmartPointer<vtkTypeInt64Array>::New();
    ids->SetNumberOfValues(static_cast<vtkIdType>(count));
    for (vtkIdType i = 0; i < static_cast<vtkIdType>(count); ++i)
    {
      ids->SetValue(i, static_cast<vtkTypeInt64>(data->GetComponent(i, 0)));
    }
    return ids;
  }

  static void checkOffsets(vtkTypeInt64Array* offsets, std::uint64_t connectivitySize,
                           const std::string& what)
  {
    if (offsets->GetNumberOfValues() == 0)
    {
      if (connectivitySize != 0)
      {
        throw InvalidInputError(what + " has connectivity but no offsets");
      }
      offsets->InsertNextValue(0);
      return;
    }
    if (offsets->GetValue(0) != 0)
    {
      throw InvalidInputError(what + ": the first offset must be 0");
    }
    for (vtkIdType i = 1; i < offsets->GetNumberOfValues(); ++i)
    {
      if (offsets->GetValue(i) < offsets->GetValue(i - 1))
      {
        throw InvalidInputError(what + ": the offsets decrease at cell " + std::to_string(i - 1));
      }
    }
    if (static_cast<std::uint64_t>(offsets->GetValue(offsets->GetNumberOfValues() - 1)) !=
        connectivitySize)
    {
      throw InvalidInputError(what + ": the last offset does not match the connectivity size");
    }
  }

  void readField(vtkFieldData* target, vtkIdType expectedTuples)
  {
    in_.word(); // the field's name
    const std::uint64_t arrays = parseCount(in_.word(), "the FIELD array count", 1u << 20);
    for (std::uint64_t a = 0; a < arrays; ++a)
    {
      const std::string name = decoded(in_.word());
      if (name == "NULL_ARRAY")
      {
        continue;
      }
      const std::string what = "the field array '" + name + "'";
      const auto components =
          static_cast<int>(parseCount(in_.word(), what + "'s component count", 1u << 16));
      const auto tuples = static_cast<vtkIdType>(parseCount(in_.word(), what + "'s tuple count"));
      if (components < 1)
      {
        throw InvalidInputError(what + " has no components");
      }
      if (expectedTuples >= 0 && tuples != expectedTuples)
      {
        throw InvalidInputError(what + " has " + std::to_string(tuples) + " tuples for " +
                                std::to_string(expectedTuples) + " elements");
      }
      vtkSmartPointer<vtkAbstractArray> array = readValues(in_.word(), tuples, components, what);
      array->SetName(name.c_str());
      target->AddArray(array);
      skipMetadataIfPresent();
    }
  }

  // Point or cell attributes; false when `keyword` is none of them.
  bool readAttribute(const std::string& keyword, vtkFieldData* attributes, vtkIdType count)
  {
    auto* data = static_cast<vtkDataSetAttributes*>(attributes);
    if (keyword == "lookup_table")
    {
      in_.word();
      const std::uint64_t size = parseCount(in_.word(), "the LOOKUP_TABLE size");
      readValues(binary_ ? "unsigned_char" : "float", static_cast<vtkIdType>(size), 4,
                 "the lookup table");
      return true;
    }
    static const std::map<std::string, int> fixedComponents = {
        {"vectors", 3},    {"normals", 3},      {"tensors", 9},   {"tensors6", 6},
        {"global_ids", 1}, {"pedigree_ids", 1}, {"edge_flags", 1}};
    std::string name;
    int components = 1;
    std::string type;
    if (keyword == "scalars")
    {
      name = decoded(in_.word());
      type = in_.word();
      const size_t mark = in_.position();
      const std::string next = in_.word();
      if (!next.empty() && std::isdigit(static_cast<unsigned char>(next[0])))
      {
        components = static_cast<int>(parseCount(next, "the SCALARS component count", 1u << 16));
      }
      else
      {
        in_.seek(mark);
      }
      if (in_.nextWordIs("lookup_table"))
      {
        in_.word();
        in_.word();
      }
    }
    else if (keyword == "color_scalars")
    {
      name = decoded(in_.word());
      components = static_cast<int>(parseCount(in_.word(), "the COLOR_SCALARS count", 1u << 16));
      type = binary_ ? "unsigned_char" : "float";
    }
    else if (keyword == "texture_coordinates")
    {
      name = decoded(in_.word());
      components = static_cast<int>(parseCount(in_.word(), "the TEXTURE_COORDINATES dimension", 3));
      type = in_.word();
    }
    else if (fixedComponents.count(keyword))
    {
      name = decoded(in_.word());
      type = in_.word();
      components = fixedComponents.at(keyword);
    }
    else
    {
      return false;
    }
    if (components < 1)
    {
      throw InvalidInputError("the " + keyword + " '" + name + "' have no components");
    }
    vtkSmartPointer<vtkAbstractArray> array =
        readValues(type, count, components, "the " + keyword + " '" + name + "'");
    array->SetName(name.c_str());
    auto* values = vtkDataArray::SafeDownCast(array);
    if (keyword == "color_scalars" && !binary_ && values)
    {
      // ASCII colours are fractions; Slicer and VTK keep them as bytes.
      vtkNew<vtkUnsignedCharArray> bytes;
      bytes->SetName(name.c_str());
      bytes->SetNumberOfComponents(components);
      bytes->SetNumberOfTuples(count);
      for (vtkIdType i = 0; i < count * components; ++i)
      {
        bytes->SetValue(
            i,
            static_cast<unsigned char>(
                std::clamp(values->GetComponent(i / components, i % components), 0.0, 1.0) * 255.0 +
                0.5));
      }
      array = bytes.Get();
      values = bytes.Get();
    }
    data->AddArray(array);
    if (values)
    {
      if (keyword == "scalars" || keyword == "color_scalars")
      {
        if (!data->GetScalars())
        {
          data->SetScalars(values);
        }
      }
      else if (keyword == "vectors")
      {
        data->SetVectors(values);
      }
      else if (keyword == "normals")
      {
        data->SetNormals(values);
      }
      else if (keyword == "texture_coordinates")
      {
        data->SetTCoords(values);
      }
      else if (keyword == "tensors" || keyword == "tensors6")
      {
        data->SetTensors(values);
      }
      else if (keyword == "global_ids")
      {
        data->SetGlobalIds(values);
      }
    }
    skipMetadataIfPresent();
    return true;
  }

  void skipMetadataIfPresent()
  {
    if (in_.nextWordIs("metadata"))
    {
      in_.word();
      skipMetadata();
    }
  }

  // A METADATA block: text lines up to an empty line.
  void skipMetadata()
  {
    in_.line();
    while (!in_.atEnd())
    {
      const std::string line = in_.line();
      if (line.find_first_not_of(" \t") == std::string::npos)
      {
        return;
      }
    }
  }

  ByteCursor in_;
  bool binary_ = false;
};

} // namespace

vtkSmartPointer<vtkPolyData> parseLegacyVtk(const std::string& bytes, LegacyVtkHeader* header)
{
  LegacyParser parser(bytes);
  LegacyVtkHeader ignored;
  return parser.parse(header ? header : &ignored);
}

} // namespace tubular::detail
