#include "IO/SimpleSurfaceFormats.h"

#include "Core/Errors.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

namespace tubular::detail
{

namespace
{

TriangleMesh fromSoup(const std::vector<std::array<float, 9>>& triangles)
{
  TriangleMesh mesh;
  mesh.V.resize(static_cast<Eigen::Index>(3 * triangles.size()), 3);
  mesh.F.resize(static_cast<Eigen::Index>(triangles.size()), 3);
  for (size_t t = 0; t < triangles.size(); ++t)
  {
    for (int k = 0; k < 3; ++k)
    {
      const auto row = static_cast<Eigen::Index>(3 * t + k);
      mesh.V.row(row) << triangles[t][3 * k], triangles[t][3 * k + 1], triangles[t][3 * k + 2];
      mesh.F(static_cast<Eigen::Index>(t), k) = static_cast<int>(row);
    }
  }
  return mesh;
}

RawSurface readAsciiStl(const std::string& text)
{
  RawSurface raw;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  raw.header = line;
  std::vector<std::array<float, 9>> triangles;
  std::array<float, 9> current{};
  int corner = 0;
  int lineNumber = 1;
  bool ended = false;
  while (std::getline(in, line))
  {
    ++lineNumber;
    std::istringstream words(line);
    std::string keyword;
    if (!(words >> keyword))
    {
      continue;
    }
    if (keyword == "vertex")
    {
      if (corner >= 3)
      {
        throw InvalidInputError("ASCII STL line " + std::to_string(lineNumber) +
                                ": a facet with more than three vertices");
      }
      if (!(words >> current[3 * corner] >> current[3 * corner + 1] >> current[3 * corner + 2]))
      {
        throw InvalidInputError("ASCII STL line " + std::to_string(lineNumber) +
                                ": a vertex needs three numbers");
      }
      ++corner;
    }
    else if (keyword == "endfacet")
    {
      if (corner != 3)
      {
        throw InvalidInputError("ASCII STL line " + std::to_string(lineNumber) +
                                ": a facet needs exactly three vertices");
      }
      triangles.push_back(current);
      corner = 0;
    }
    else if (keyword == "endsolid")
    {
      ended = true;
      break;
    }
    else if (keyword != "facet" && keyword != "outer" && keyword != "endloop")
    {
      throw InvalidInputError("ASCII STL line " + std::to_string(lineNumber) + ": unexpected '" +
                              keyword + "'");
    }
  }
  if (!ended)
  {
    throw InvalidInputError("the ASCII STL file is truncated (no 'endsolid' after " +
                            std::to_string(triangles.size()) + " facets)");
  }
  raw.mesh = fromSoup(triangles);
  return raw;
}

RawSurface readBinaryStl(const std::string& bytes)
{
  RawSurface raw;
  if (bytes.size() < 84)
  {
    throw InvalidInputError("the binary STL file is truncated (" + std::to_string(bytes.size()) +
                            " bytes, shorter than its 84-byte header)");
  }
  raw.header.assign(bytes.data(), bytes.data() + 80);
  std::uint32_t count = 0;
  std::memcpy(&count, bytes.data() + 80, 4);
  const std::uint64_t expected = 84 + 50ull * count;
  if (bytes.size() < expected)
  {
    throw InvalidInputError("the binary STL file is truncated: its header announces " +
                            std::to_string(count) + " triangles (" + std::to_string(expected) +
                            " bytes) but it has " + std::to_string(bytes.size()) + " bytes");
  }
  std::vector<std::array<float, 9>> triangles(count);
  for (std::uint32_t t = 0; t < count; ++t)
  {
    std::memcpy(triangles[t].data(), bytes.data() + 84 + 50ull * t + 12, 36);
  }
  raw.mesh = fromSoup(triangles);
  return raw;
}

bool looksLikeText(const std::string& bytes)
{
  const size_t probe = std::min<size_t>(bytes.size(), 4096);
  for (size_t i = 0; i < probe; ++i)
  {
    const auto c = static_cast<unsigned char>(bytes[i]);
    if (c < 9 || (c > 13 && c < 32) || c == 127)
    {
      return false;
    }
  }
  return true;
}

std::string readWholeFile(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  if (!in)
  {
    throw InvalidInputError("cannot be opened for reading");
  }
  std::ostringstream content;
  content << in.rdbuf();
  return content.str();
}

} // namespace

RawSurface readStl(const std::string& path)
{
  const std::string bytes = readWholeFile(path);
  if (bytes.empty())
  {
    throw InvalidInputError("the file is empty");
  }
  // A binary file whose size matches its triangle count is binary even if it starts with
  // "solid" (some exporters do that).
  if (bytes.size() >= 84)
  {
    std::uint32_t count = 0;
    std::memcpy(&count, bytes.data() + 80, 4);
    if (bytes.size() == 84 + 50ull * count)
    {
      return readBinaryStl(bytes);
    }
  }
  const size_t first = bytes.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && bytes.compare(first, 5, "solid") == 0 && looksLikeText(bytes))
  {
    return readAsciiStl(bytes.substr(first));
  }
  return readBinaryStl(bytes);
}

std::string encodeStl(const TriangleMesh& mesh, const std::string& header)
{
  std::string bytes(84 + 50 * static_cast<size_t>(mesh.faceCount()), '\0');
  std::memcpy(bytes.data(), header.data(), std::min<size_t>(header.size(), 80));
  const auto count = static_cast<std::uint32_t>(mesh.faceCount());
  std::memcpy(bytes.data() + 80, &count, 4);
  for (int f = 0; f < mesh.faceCount(); ++f)
  {
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)),
                          c = mesh.V.row(mesh.F(f, 2));
    Eigen::Vector3d n = (b - a).cross(c - a);
    if (n.norm() > 0.0)
    {
      n.normalize();
    }
    float record[12];
    for (int k = 0; k < 3; ++k)
    {
      record[k] = static_cast<float>(n[k]);
      record[3 + k] = static_cast<float>(a[k]);
      record[6 + k] = static_cast<float>(b[k]);
      record[9 + k] = static_cast<float>(c[k]);
    }
    std::memcpy(bytes.data() + 84 + 50 * static_cast<size_t>(f), record, sizeof(record));
  }
  return bytes;
}

RawSurface readObj(const std::string& path)
{
  const std::string text = readWholeFile(path);
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
  {
    throw InvalidInputError("the file is empty");
  }
  RawSurface raw;
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> faces;
  std::istringstream in(text);
  std::string line;
  int lineNumber = 0;
  while (std::getline(in, line))
  {
    ++lineNumber;
    if (!line.empty() && line[0] == '#')
    {
      raw.header += line + "\n";
      continue;
    }
    std::istringstream words(line);
    std::string keyword;
    if (!(words >> keyword))
    {
      continue;
    }
    if (keyword == "v")
    {
      // strtod rather than >>, so that "nan" and "inf" reach the validation that names them.
      Eigen::Vector3d x;
      std::string token[3];
      char* end[3] = {nullptr, nullptr, nullptr};
      words >> token[0] >> token[1] >> token[2];
      for (int k = 0; k < 3; ++k)
      {
        x[k] = std::strtod(token[k].c_str(), &end[k]);
      }
      if (token[2].empty() || *end[0] || *end[1] || *end[2])
      {
        throw InvalidInputError("OBJ line " + std::to_string(lineNumber) +
                                ": a vertex needs three numbers");
      }
      vertices.push_back(x);
    }
    else if (keyword == "f")
    {
      std::vector<int> corners;
      std::string token;
      while (words >> token)
      {
        const long index = std::strtol(token.c_str(), nullptr, 10);
        const long resolved = index < 0 ? static_cast<long>(vertices.size()) + index : index - 1;
        if (index == 0 || resolved < 0 || resolved >= static_cast<long>(vertices.size()))
        {
          throw InvalidInputError("OBJ line " + std::to_string(lineNumber) +
                                  ": face refers to a vertex that does not exist");
        }
        corners.push_back(static_cast<int>(resolved));
      }
      if (corners.size() < 3)
      {
        throw InvalidInputError("OBJ line " + std::to_string(lineNumber) +
                                ": a face needs at least three vertices");
      }
      for (size_t k = 1; k + 1 < corners.size(); ++k)
      {
        faces.emplace_back(corners[0], corners[k], corners[k + 1]);
      }
    }
  }
  raw.mesh.V.resize(static_cast<Eigen::Index>(vertices.size()), 3);
  for (size_t v = 0; v < vertices.size(); ++v)
  {
    raw.mesh.V.row(static_cast<Eigen::Index>(v)) = vertices[v].transpose();
  }
  raw.mesh.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f)
  {
    raw.mesh.F.row(static_cast<Eigen::Index>(f)) = faces[f].transpose();
  }
  return raw;
}

std::string encodeObj(const TriangleMesh& mesh, const std::string& comment)
{
  std::ostringstream out;
  out << "# " << comment << "\n";
  out.precision(17);
  for (int v = 0; v < mesh.vertexCount(); ++v)
  {
    out << "v " << mesh.V(v, 0) << " " << mesh.V(v, 1) << " " << mesh.V(v, 2) << "\n";
  }
  for (int f = 0; f < mesh.faceCount(); ++f)
  {
    out << "f " << mesh.F(f, 0) + 1 << " " << mesh.F(f, 1) + 1 << " " << mesh.F(f, 2) + 1 << "\n";
  }
  return out.str();
}

} // namespace tubular::detail
