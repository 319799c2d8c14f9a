#include "IO/NrrdIO.h"

#include "Core/Errors.h"
#include "IO/AtomicFile.h"
#include "IO/ImageFileCheck.h"

#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkMatrix4x4.h>
#include <vtkPointData.h>
#include <vtkType.h>

#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

namespace tubular
{

namespace
{

const std::map<int, std::string> kTypeNames = {
    {VTK_CHAR, "int8"},           {VTK_SIGNED_CHAR, "int8"},      {VTK_UNSIGNED_CHAR, "uint8"},
    {VTK_SHORT, "int16"},         {VTK_UNSIGNED_SHORT, "uint16"}, {VTK_INT, "int32"},
    {VTK_UNSIGNED_INT, "uint32"}, {VTK_FLOAT, "float"},           {VTK_DOUBLE, "double"}};

int typeFromName(const std::string& name)
{
  static const std::map<std::string, int> types = {{"int8", VTK_SIGNED_CHAR},
                                                   {"signed char", VTK_SIGNED_CHAR},
                                                   {"uint8", VTK_UNSIGNED_CHAR},
                                                   {"uchar", VTK_UNSIGNED_CHAR},
                                                   {"unsigned char", VTK_UNSIGNED_CHAR},
                                                   {"int16", VTK_SHORT},
                                                   {"short", VTK_SHORT},
                                                   {"uint16", VTK_UNSIGNED_SHORT},
                                                   {"ushort", VTK_UNSIGNED_SHORT},
                                                   {"unsigned short", VTK_UNSIGNED_SHORT},
                                                   {"int32", VTK_INT},
                                                   {"int", VTK_INT},
                                                   {"uint32", VTK_UNSIGNED_INT},
                                                   {"uint", VTK_UNSIGNED_INT},
                                                   {"unsigned int", VTK_UNSIGNED_INT},
                                                   {"float", VTK_FLOAT},
                                                   {"double", VTK_DOUBLE}};
  const auto found = types.find(name);
  return found == types.end() ? -1 : found->second;
}

std::string trimmed(const std::string& text)
{
  const auto first = text.find_first_not_of(" \t\r");
  const auto last = text.find_last_not_of(" \t\r");
  return first == std::string::npos ? "" : text.substr(first, last - first + 1);
}

// "(a,b,c) (d,e,f) (g,h,i)" -> vectors; a vector that is not three finite numbers is dropped,
// so that the caller's count check fails.
std::vector<std::array<double, 3>> parseVectors(const std::string& text)
{
  std::vector<std::array<double, 3>> vectors;
  size_t position = 0;
  while ((position = text.find('(', position)) != std::string::npos)
  {
    const size_t end = text.find(')', position);
    if (end == std::string::npos)
    {
      break;
    }
    std::string inside = text.substr(position + 1, end - position - 1);
    for (char& c : inside)
    {
      if (c == ',')
      {
        c = ' ';
      }
    }
    std::istringstream in(inside);
    std::array<double, 3> v{};
    std::string rest;
    if (in >> v[0] >> v[1] >> v[2] && !(in >> rest) && std::isfinite(v[0]) && std::isfinite(v[1]) &&
        std::isfinite(v[2]))
    {
      vectors.push_back(v);
    }
    position = end + 1;
  }
  return vectors;
}

} // namespace

void writeNrrd(vtkImageData* image, vtkMatrix4x4* ijkToRas, const std::string& path)
{
  vtkDataArray* scalars = image ? image->GetPointData()->GetScalars() : nullptr;
  if (!scalars || scalars->GetNumberOfComponents() != 1)
  {
    throw InvalidInputError("'" + path + "': only single-component images are written as NRRD");
  }
  const auto type = kTypeNames.find(scalars->GetDataType());
  if (type == kTypeNames.end())
  {
    throw InvalidInputError("'" + path + "': scalar type " + scalars->GetDataTypeAsString() +
                            " cannot be written as NRRD");
  }
  int dims[3];
  image->GetDimensions(dims);
  // Slicer's convention: the file is LPS; RAS -> LPS negates the first two rows.
  double m[3][4];
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 4; ++c)
    {
      m[r][c] = (r < 2 ? -1.0 : 1.0) * ijkToRas->GetElement(r, c);
    }
  }
  std::ostringstream header;
  header.precision(17);
  header << "NRRD0004\n# Complete NRRD file format specification at:\n"
         << "# http://teem.sourceforge.net/nrrd/format.html\n"
         << "type: " << type->second << "\ndimension: 3\nspace: left-posterior-superior\n"
         << "sizes: " << dims[0] << " " << dims[1] << " " << dims[2] << "\nspace directions:";
  for (int c = 0; c < 3; ++c)
  {
    header << " (" << m[0][c] << "," << m[1][c] << "," << m[2][c] << ")";
  }
  header << "\nkinds: domain domain domain\nendian: little\nencoding: raw\n"
         << "space origin: (" << m[0][3] << "," << m[1][3] << "," << m[2][3] << ")\n\n";
  const std::string_view data(
      static_cast<const char*>(scalars->GetVoidPointer(0)),
      static_cast<size_t>(scalars->GetNumberOfTuples() * scalars->GetDataTypeSize()));
  writeFileAtomically(path, {header.str(), data});
}

vtkSmartPointer<vtkImageData> readNrrd(const std::string& path, vtkMatrix4x4* ijkToRas)
{
  std::ifstream in(path, std::ios::binary);
  if (!in)
  {
    throw InvalidInputError("'" + path + "': cannot be opened (" + std::strerror(errno) + ")");
  }
  try
  {
    // Sizes, directions, origin and the data's length, before anything is allocated.
    detail::checkImageFile(path);
  }
  catch (const InvalidInputError& problem)
  {
    throw InvalidInputError("'" + path + "': " + problem.what());
  }
  std::string line;
  std::getline(in, line);
  std::map<std::string, std::string> fields;
  while (std::getline(in, line))
  {
    line = trimmed(line);
    if (line.empty())
    {
      break;
    }
    if (line[0] == '#')
    {
      continue;
    }
    const auto colon = line.find(':');
    if (colon != std::string::npos && line.find(":=") == std::string::npos)
    {
      fields[trimmed(line.substr(0, colon))] = trimmed(line.substr(colon + 1));
    }
  }
  const auto field = [&](const char* name)
  {
    const auto found = fields.find(name);
    if (found == fields.end())
    {
      throw InvalidInputError("'" + path + "': the NRRD header has no '" + name + "' field");
    }
    return found->second;
  };
  if (field("dimension") != "3")
  {
    throw InvalidInputError("'" + path + "': only 3D NRRD images are read here");
  }
  if (field("encoding") != "raw")
  {
    throw InvalidInputError("'" + path + "': NRRD encoding '" + field("encoding") +
                            "' is not read here");
  }
  if (fields.count("endian") && fields["endian"] == "big")
  {
    throw InvalidInputError("'" + path + "': big-endian NRRD data are not read here");
  }
  const int type = typeFromName(field("type"));
  if (type < 0)
  {
    throw InvalidInputError("'" + path + "': NRRD type '" + field("type") + "' is not supported");
  }
  int dims[3] = {0, 0, 0};
  std::istringstream sizes(field("sizes"));
  sizes >> dims[0] >> dims[1] >> dims[2];
  const auto directions = parseVectors(field("space directions"));
  const auto origin = parseVectors(field("space origin"));
  if (!sizes || dims[0] < 1 || dims[1] < 1 || dims[2] < 1 || directions.size() != 3 ||
      origin.size() != 1)
  {
    throw InvalidInputError("'" + path + "': NRRD sizes, space directions or origin are malformed");
  }
  const std::string space = fields.count("space") ? fields["space"] : "left-posterior-superior";
  const bool lps = space == "left-posterior-superior" || space == "LPS";
  if (!lps && space != "right-anterior-superior" && space != "RAS")
  {
    throw InvalidInputError("'" + path + "': NRRD space '" + space + "' is not supported");
  }
  ijkToRas->Identity();
  for (int r = 0; r < 3; ++r)
  {
    const double sign = lps && r < 2 ? -1.0 : 1.0;
    for (int c = 0; c < 3; ++c)
    {
      ijkToRas->SetElement(r, c, sign * directions[c][r]);
    }
    ijkToRas->SetElement(r, 3, sign * origin[0][r]);
  }
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(dims);
  image->AllocateScalars(type, 1);
  vtkDataArray* scalars = image->GetPointData()->GetScalars();
  const auto bytes =
      static_cast<std::streamsize>(scalars->GetNumberOfTuples() * scalars->GetDataTypeSize());
  in.read(static_cast<char*>(scalars->GetVoidPointer(0)), bytes);
  if (in.gcount() != bytes)
  {
    throw InvalidInputError("'" + path + "': the NRRD data are truncated");
  }
  return image;
}

} // namespace tubular
