#include "IO/PlyFormat.h"

#include "Core/Errors.h"
#include "IO/ByteCursor.h"

#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkFloatArray.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkTypeInt64Array.h>
#include <vtkUnsignedCharArray.h>

#include <cstdlib>
#include <cstring>
#include <map>
#include <sstream>
#include <vector>

namespace tubular::detail
{

namespace
{

enum class Encoding
{
  Ascii,
  LittleEndian,
  BigEndian
};

struct ScalarType
{
  int bytes = 0;
  bool integer = false;
  bool isSigned = false;
};

ScalarType scalarType(const std::string& name)
{
  static const std::map<std::string, ScalarType> types = {
      {"char", {1, true, true}},    {"int8", {1, true, true}},     {"uchar", {1, true, false}},
      {"uint8", {1, true, false}},  {"short", {2, true, true}},    {"int16", {2, true, true}},
      {"ushort", {2, true, false}}, {"uint16", {2, true, false}},  {"int", {4, true, true}},
      {"int32", {4, true, true}},   {"uint", {4, true, false}},    {"uint32", {4, true, false}},
      {"float", {4, false, true}},  {"float32", {4, false, true}}, {"double", {8, false, true}},
      {"float64", {8, false, true}}};
  const auto found = types.find(name);
  if (found == types.end())
  {
    throw InvalidInputError("the PLY header names an unknown type '" + name.substr(0, 40) + "'");
  }
  return found->second;
}

struct Property
{
  std::string name;
  ScalarType type;
  bool list = false;
  ScalarType countType;
};

struct Element
{
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> properties;
};

class PlyParser
{
public:
  explicit PlyParser(const std::string& bytes) : in_(bytes) {}

  vtkSmartPointer<vtkPolyData> parse(std::string* header)
  {
    readHeader(header);
    auto output = vtkSmartPointer<vtkPolyData>::New();
    bool sawVertices = false;
    for (const Element& element : elements_)
    {
      if (element.name == "vertex")
      {
        readVertices(element, output);
        sawVertices = true;
      }
      else if (element.name == "face")
      {
        if (!sawVertices)
        {
          throw InvalidInputError("the PLY face element comes before the vertex element");
        }
        readFaces(element, output);
      }
      else
      {
        for (std::uint64_t i = 0; i < element.count; ++i)
        {
          for (const Property& property : element.properties)
          {
            skipProperty(property, element.name);
          }
        }
      }
    }
    if (!sawVertices)
    {
      throw InvalidInputError("the PLY file has no vertex element");
    }
    return output;
  }

private:
  void readHeader(std::string* header)
  {
    if (in_.line() != "ply")
    {
      throw InvalidInputError("is not a PLY file (it does not start with 'ply')");
    }
    bool ended = false;
    while (!in_.atEnd())
    {
      const std::string line = in_.line();
      std::istringstream words(line);
      std::string keyword;
      words >> keyword;
      if (keyword == "format")
      {
        std::string format;
        words >> format;
        if (format == "ascii")
        {
          encoding_ = Encoding::Ascii;
        }
        else if (format == "binary_little_endian")
        {
          encoding_ = Encoding::LittleEndian;
        }
        else if (format == "binary_big_endian")
        {
          encoding_ = Encoding::BigEndian;
        }
        else
        {
          throw InvalidInputError("unknown PLY format '" + format.substr(0, 40) + "'");
        }
        sawFormat_ = true;
      }
      else if (keyword == "comment" || keyword == "obj_info")
      {
        *header += line.substr(std::min(line.size(), keyword.size() + 1)) + "\n";
      }
      else if (keyword == "element")
      {
        Element element;
        std::string count;
        words >> element.name >> count;
        element.count = parseCount(count, "the PLY element '" + element.name + "' count");
        elements_.push_back(element);
      }
      else if (keyword == "property")
      {
        if (elements_.empty())
        {
          throw InvalidInputError("the PLY header has a property before any element");
        }
        Property property;
        std::string type;
        words >> type;
        if (type == "list")
        {
          std::string countType, itemType;
          words >> countType >> itemType;
          property.list = true;
          property.countType = scalarType(countType);
          property.type = scalarType(itemType);
        }
        else
        {
          property.type = scalarType(type);
        }
        words >> property.name;
        if (property.list && !property.countType.integer)
        {
          throw InvalidInputError("the PLY list '" + property.name + "' has a non-integer count");
        }
        elements_.back().properties.push_back(property);
      }
      else if (keyword == "end_header")
      {
        ended = true;
        break;
      }
      else if (!keyword.empty())
      {
        throw InvalidInputError("unexpected PLY header line '" + line.substr(0, 60) + "'");
      }
    }
    if (!ended)
    {
      throw InvalidInputError("the PLY header has no end_header line (the file is truncated)");
    }
    if (!sawFormat_)
    {
      throw InvalidInputError("the PLY header has no format line");
    }
  }

  // The smallest number of bytes one item of `element` can take.
  std::uint64_t minimumItemBytes(const Element& element) const
  {
    std::uint64_t bytes = 0;
    for (const Property& property : element.properties)
    {
      bytes += encoding_ == Encoding::Ascii ? 2
               : property.list              ? property.countType.bytes
                                            : property.type.bytes;
    }
    return bytes;
  }

  void requireItems(const Element& element)
  {
    const std::uint64_t needed = checkedProduct(element.count, minimumItemBytes(element),
                                                "the PLY element '" + element.name + "'");
    // An ASCII file's last value may end the file without a separator.
    if (needed > in_.remaining() + (encoding_ == Encoding::Ascii ? 1 : 0))
    {
      throw InvalidInputError("the file is truncated: its header announces " +
                              std::to_string(element.count) + " " + element.name +
                              " elements (at least " + std::to_string(needed) + " bytes) but " +
                              std::to_string(in_.remaining()) + " bytes are left");
    }
  }

  double value(const ScalarType& type, const std::string& what)
  {
    if (encoding_ == Encoding::Ascii)
    {
      const std::string token = in_.word();
      char* end = nullptr;
      const double result = std::strtod(token.c_str(), &end);
      if (token.empty() || *end)
      {
        throw InvalidInputError(token.empty()
                                    ? "the file is truncated in the " + what + " data"
                                    : "the " + what + " data hold '" + token.substr(0, 40) +
                                          "' where a number belongs");
      }
      return result;
    }
    const char* raw = in_.take(type.bytes, "the " + what + " data");
    unsigned char bytes[8];
    for (int k = 0; k < type.bytes; ++k)
    {
      bytes[k] = static_cast<unsigned char>(
          raw[encoding_ == Encoding::BigEndian ? type.bytes - 1 - k : k]);
    }
    if (!type.integer)
    {
      if (type.bytes == 4)
      {
        float f;
        std::memcpy(&f, bytes, 4);
        return f;
      }
      double d;
      std::memcpy(&d, bytes, 8);
      return d;
    }
    std::uint64_t u = 0;
    for (int k = type.bytes - 1; k >= 0; --k)
    {
      u = (u << 8) | bytes[k];
    }
    if (type.isSigned && (u >> (8 * type.bytes - 1)) & 1)
    {
      return static_cast<double>(static_cast<std::int64_t>(u) -
                                 (static_cast<std::int64_t>(1) << (8 * type.bytes)));
    }
    return static_cast<double>(u);
  }

  void skipProperty(const Property& property, const std::string& element)
  {
    if (!property.list)
    {
      value(property.type, element);
      return;
    }
    const double count = value(property.countType, element);
    if (count < 0)
    {
      throw InvalidInputError("the PLY " + element + " data hold a list of negative length");
    }
    const auto n = static_cast<std::uint64_t>(count);
    if (encoding_ != Encoding::Ascii)
    {
      in_.take(checkedProduct(n, property.type.bytes, element), "the " + element + " data");
      return;
    }
    for (std::uint64_t k = 0; k < n; ++k)
    {
      value(property.type, element);
    }
  }

  void readVertices(const Element& element, vtkPolyData* output)
  {
    requireItems(element);
    std::map<std::string, int> slot;
    for (size_t p = 0; p < element.properties.size(); ++p)
    {
      if (!element.properties[p].list)
      {
        slot[element.properties[p].name] = static_cast<int>(p);
      }
    }
    for (const char* axis : {"x", "y", "z"})
    {
      if (!slot.count(axis))
      {
        throw InvalidInputError(std::string("the PLY vertices have no '") + axis + "' property");
      }
    }
    const auto count = static_cast<vtkIdType>(element.count);
    vtkNew<vtkPoints> points;
    points->SetDataTypeToDouble();
    points->SetNumberOfPoints(count);
    const auto group = [&](std::initializer_list<const char*> names)
    {
      std::vector<int> indices;
      for (const char* name : names)
      {
        if (slot.count(name))
        {
          indices.push_back(slot[name]);
        }
      }
      return indices;
    };
    const std::vector<int> normals = group({"nx", "ny", "nz"});
    std::vector<int> colours = group({"red", "green", "blue", "alpha"});
    std::vector<int> texture = group({"u", "v"});
    if (texture.size() != 2)
    {
      texture = group({"s", "t"});
    }
    if (texture.size() != 2)
    {
      texture = group({"texture_u", "texture_v"});
    }
    vtkNew<vtkFloatArray> normalArray, textureArray;
    vtkNew<vtkUnsignedCharArray> colourArray;
    if (normals.size() == 3)
    {
      normalArray->SetName("Normals");
      normalArray->SetNumberOfComponents(3);
      normalArray->SetNumberOfTuples(count);
    }
    if (colours.size() >= 3)
    {
      colours.resize(colours.size() == 4 ? 4 : 3);
      colourArray->SetName(colours.size() == 4 ? "RGBA" : "RGB");
      colourArray->SetNumberOfComponents(static_cast<int>(colours.size()));
      colourArray->SetNumberOfTuples(count);
    }
    if (texture.size() == 2)
    {
      textureArray->SetName("TCoords");
      textureArray->SetNumberOfComponents(2);
      textureArray->SetNumberOfTuples(count);
    }
    std::vector<double> values(element.properties.size());
    for (vtkIdType i = 0; i < count; ++i)
    {
      for (size_t p = 0; p < element.properties.size(); ++p)
      {
        const Property& property = element.properties[p];
        if (property.list)
        {
          skipProperty(property, "vertex");
        }
        else
        {
          values[p] = value(property.type, "vertex");
        }
      }
      points->SetPoint(i, values[slot["x"]], values[slot["y"]], values[slot["z"]]);
      if (normals.size() == 3)
      {
        normalArray->SetTuple3(i, values[normals[0]], values[normals[1]], values[normals[2]]);
      }
      for (size_t k = 0; colours.size() >= 3 && k < colours.size(); ++k)
      {
        colourArray->SetTypedComponent(i, static_cast<int>(k),
                                       static_cast<unsigned char>(values[colours[k]]));
      }
      if (texture.size() == 2)
      {
        textureArray->SetTuple2(i, values[texture[0]], values[texture[1]]);
      }
    }
    output->SetPoints(points);
    if (normals.size() == 3)
    {
      output->GetPointData()->SetNormals(normalArray);
    }
    if (colours.size() >= 3)
    {
      output->GetPointData()->SetScalars(colourArray);
    }
    if (texture.size() == 2)
    {
      output->GetPointData()->SetTCoords(textureArray);
    }
  }

  void readFaces(const Element& element, vtkPolyData* output)
  {
    requireItems(element);
    int indexProperty = -1;
    for (size_t p = 0; p < element.properties.size(); ++p)
    {
      const Property& property = element.properties[p];
      if (property.list && (property.name == "vertex_indices" || property.name == "vertex_index"))
      {
        indexProperty = static_cast<int>(p);
      }
    }
    if (indexProperty < 0)
    {
      throw InvalidInputError("the PLY faces have no vertex_indices list");
    }
    const vtkIdType vertexCount = output->GetNumberOfPoints();
    vtkNew<vtkTypeInt64Array> offsets, connectivity;
    offsets->SetNumberOfValues(static_cast<vtkIdType>(element.count + 1));
    offsets->SetValue(0, 0);
    connectivity->Allocate(static_cast<vtkIdType>(3 * element.count));
    for (std::uint64_t f = 0; f < element.count; ++f)
    {
      for (size_t p = 0; p < element.properties.size(); ++p)
      {
        const Property& property = element.properties[p];
        if (static_cast<int>(p) != indexProperty)
        {
          skipProperty(property, "face");
          continue;
        }
        const double n = value(property.countType, "face");
        if (n < 0)
        {
          throw InvalidInputError("the PLY face " + std::to_string(f) +
                                  " has a negative vertex count");
        }
        const std::string what = "face " + std::to_string(f) + " of " +
                                 std::to_string(element.count) + " (" +
                                 std::to_string(static_cast<long long>(n)) + " vertices)";
        if (encoding_ == Encoding::Ascii)
        {
          if (n > static_cast<double>(in_.remaining()) / 2 + 1)
          {
            throw InvalidInputError("the file is truncated in " + what);
          }
        }
        else
        {
          in_.require(checkedProduct(static_cast<std::uint64_t>(n), property.type.bytes, what),
                      what);
        }
        for (long long k = 0; k < static_cast<long long>(n); ++k)
        {
          const double index = value(property.type, "face");
          if (!(index >= 0 && index < static_cast<double>(vertexCount)) ||
              index != static_cast<double>(static_cast<long long>(index)))
          {
            throw InvalidInputError("the PLY face " + std::to_string(f) + " refers to vertex " +
                                    std::to_string(static_cast<long long>(index)) + " of " +
                                    std::to_string(vertexCount));
          }
          connectivity->InsertNextValue(static_cast<vtkTypeInt64>(index));
        }
      }
      offsets->SetValue(static_cast<vtkIdType>(f + 1), connectivity->GetNumberOfValues());
    }
    vtkNew<vtkCellArray> polygons;
    polygons->SetData(offsets, connectivity);
    output->SetPolys(polygons);
  }

  ByteCursor in_;
  Encoding encoding_ = Encoding::Ascii;
  bool sawFormat_ = false;
  std::vector<Element> elements_;
};

template <typename T>
void append(std::string& bytes, T value)
{
  bytes.append(reinterpret_cast<const char*>(&value), sizeof(T));
}

} // namespace

std::string encodePly(vtkPolyData* surface, const std::string& comment)
{
  vtkDataArray* normals = surface->GetPointData()->GetNormals();
  vtkDataArray* texture = surface->GetPointData()->GetTCoords();
  const bool withNormals = normals && normals->GetNumberOfComponents() == 3;
  const bool withTexture = texture && texture->GetNumberOfComponents() >= 2;
  vtkCellArray* polygons = surface->GetPolys();
  std::ostringstream header;
  header << "ply\nformat binary_little_endian 1.0\ncomment " << comment << "\nelement vertex "
         << surface->GetNumberOfPoints()
         << "\nproperty double x\nproperty double y\nproperty double z\n";
  if (withNormals)
  {
    header << "property float nx\nproperty float ny\nproperty float nz\n";
  }
  if (withTexture)
  {
    header << "property float u\nproperty float v\n";
  }
  header << "element face " << polygons->GetNumberOfCells()
         << "\nproperty list uchar int vertex_indices\nend_header\n";
  std::string bytes = header.str();
  bytes.reserve(bytes.size() + 40 * static_cast<size_t>(surface->GetNumberOfPoints()) +
                13 * static_cast<size_t>(polygons->GetNumberOfCells()));
  for (vtkIdType i = 0; i < surface->GetNumberOfPoints(); ++i)
  {
    double x[3];
    surface->GetPoint(i, x);
    append(bytes, x[0]);
    append(bytes, x[1]);
    append(bytes, x[2]);
    for (int k = 0; withNormals && k < 3; ++k)
    {
      append(bytes, static_cast<float>(normals->GetComponent(i, k)));
    }
    for (int k = 0; withTexture && k < 2; ++k)
    {
      append(bytes, static_cast<float>(texture->GetComponent(i, k)));
    }
  }
  vtkNew<vtkIdList> cell;
  for (vtkIdType c = 0; c < polygons->GetNumberOfCells(); ++c)
  {
    polygons->GetCellAtId(c, cell);
    if (cell->GetNumberOfIds() > 255)
    {
      throw InvalidInputError("a polygon has more than 255 corners, more than PLY lists hold");
    }
    append(bytes, static_cast<unsigned char>(cell->GetNumberOfIds()));
    for (vtkIdType k = 0; k < cell->GetNumberOfIds(); ++k)
    {
      append(bytes, static_cast<std::int32_t>(cell->GetId(k)));
    }
  }
  return bytes;
}

vtkSmartPointer<vtkPolyData> parsePly(const std::string& bytes, std::string* header)
{
  PlyParser parser(bytes);
  std::string ignored;
  return parser.parse(header ? header : &ignored);
}

} // namespace tubular::detail
