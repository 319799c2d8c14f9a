#include "IO/MarkupsIO.h"

#include "Core/Errors.h"
#include "IO/AtomicFile.h"
#include "IO/FileProblem.h"
#include "Scene/vtkTubularMarkupsNode.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>

namespace tubular
{

void writeMarkups(vtkTubularMarkupsNode* node, const std::string& path, CoordinateSystem space)
{
  using nlohmann::json;
  const double flip = space == CoordinateSystem::LPS ? -1.0 : 1.0;
  json points = json::array();
  for (int i = 0; i < node->GetNumberOfControlPoints(); ++i)
  {
    double p[3];
    node->GetNthControlPointPosition(i, p);
    points.push_back({{"id", std::to_string(i + 1)},
                      {"label", node->GetNthControlPointLabel(i)},
                      {"description", node->GetNthControlPointDescription(i)},
                      {"associatedNodeID", ""},
                      {"position", {flip * p[0], flip * p[1], p[2]}},
                      {"orientation", {-1.0, -0.0, -0.0, -0.0, -1.0, -0.0, 0.0, 0.0, 1.0}},
                      {"selected", true},
                      {"locked", false},
                      {"visibility", true},
                      {"positionStatus", "defined"}});
  }
  const json markup = {{"type", node->GetMarkupType()},
                       {"name", node->GetName()},
                       {"coordinateSystem", coordinateSystemName(space)},
                       {"coordinateUnits", "mm"},
                       {"locked", false},
                       {"fixedNumberOfControlPoints", false},
                       {"labelFormat", "%N-%d"},
                       {"lastUsedControlPointNumber", node->GetNumberOfControlPoints()},
                       {"controlPoints", points},
                       {"measurements", json::array()}};
  const json document = {{"@schema", kMarkupsSchema}, {"markups", json::array({markup})}};
  writeFileAtomically(path, {document.dump(4), "\n"});
}

namespace
{

// Legacy Slicer fiducial list: '#' header lines (coordinate system, columns), then
// id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID per point.
vtkSmartPointer<vtkTubularMarkupsNode> readFcsv(const std::string& path)
{
  requireReadable(path);
  std::ifstream in(path);
  if (!in)
  {
    throw InvalidInputError("'" + path + "': cannot be read");
  }
  auto node = vtkSmartPointer<vtkTubularMarkupsNode>::New();
  node->SetMarkupType("Fiducial");
  bool lps = false; // fcsv files without a coordinate system line are RAS (Slicer before 4.11)
  std::vector<std::string> columns = {"id", "x", "y", "z"};
  std::string line;
  int number = 0;
  while (std::getline(in, line))
  {
    ++number;
    if (!line.empty() && line.back() == '\r')
    {
      line.pop_back();
    }
    if (line.empty())
    {
      continue;
    }
    if (line[0] == '#')
    {
      const auto equals = line.find('=');
      if (equals == std::string::npos)
      {
        continue;
      }
      std::string key = line.substr(1, equals - 1), value = line.substr(equals + 1);
      key.erase(0, key.find_first_not_of(' '));
      key.erase(key.find_last_not_of(' ') + 1);
      value.erase(0, value.find_first_not_of(' '));
      if (key == "CoordinateSystem")
      {
        lps = value.rfind("LPS", 0) == 0 || value.rfind("1", 0) == 0;
      }
      else if (key == "columns")
      {
        columns.clear();
        std::stringstream names(value);
        std::string name;
        while (std::getline(names, name, ','))
        {
          columns.push_back(name);
        }
      }
      continue;
    }
    std::vector<std::string> cells;
    std::stringstream row(line);
    std::string cell;
    while (std::getline(row, cell, ','))
    {
      cells.push_back(cell);
    }
    const auto column = [&](const char* name) -> int
    {
      const auto found = std::find(columns.begin(), columns.end(), name);
      return found == columns.end() ? -1 : static_cast<int>(found - columns.begin());
    };
    const int x = column("x"), y = column("y"), z = column("z"), label = column("label"),
              description = column("desc");
    if (x < 0 || y < 0 || z < 0 || static_cast<int>(cells.size()) <= std::max({x, y, z}))
    {
      throw InvalidInputError("'" + path + "': line " + std::to_string(number) +
                              " has no x, y and z");
    }
    double p[3];
    try
    {
      p[0] = std::stod(cells[x]);
      p[1] = std::stod(cells[y]);
      p[2] = std::stod(cells[z]);
    }
    catch (const std::exception&)
    {
      throw InvalidInputError("'" + path + "': line " + std::to_string(number) +
                              " has a coordinate that is not a number");
    }
    const double flip = lps ? -1.0 : 1.0;
    const std::string name =
        label >= 0 && label < static_cast<int>(cells.size()) ? cells[label] : "";
    const int added = node->AddControlPoint(flip * p[0], flip * p[1], p[2],
                                            name.empty() ? nullptr : name.c_str());
    if (description >= 0 && description < static_cast<int>(cells.size()))
    {
      node->SetNthControlPointDescription(added, cells[description].c_str());
    }
  }
  return node;
}

} // namespace

vtkSmartPointer<vtkTubularMarkupsNode> readMarkups(const std::string& path)
{
  using nlohmann::json;
  if (path.size() > 5 && path.compare(path.size() - 5, 5, ".fcsv") == 0)
  {
    return readFcsv(path);
  }
  requireReadable(path);
  std::ifstream in(path);
  if (!in)
  {
    throw InvalidInputError("'" + path + "': cannot be read");
  }
  json document;
  try
  {
    in >> document;
  }
  catch (const json::exception& error)
  {
    throw InvalidInputError("'" + path + "': not valid JSON (" + error.what() + ")");
  }
  const std::regex schema(".*markups-schema-v1\\.[0-9]+\\.[0-9]+\\.json#*$", std::regex::icase);
  if (!document.is_object() || !document.contains("@schema") || !document["@schema"].is_string() ||
      !std::regex_match(document["@schema"].get<std::string>(), schema))
  {
    throw InvalidInputError("'" + path + "': not a Slicer markups file (no markups @schema)");
  }
  if (!document.contains("markups") || !document["markups"].is_array() ||
      document["markups"].empty())
  {
    throw InvalidInputError("'" + path + "': the file holds no markup");
  }
  const json& markup = document["markups"][0];
  const auto fail = [&](const std::string& problem)
  { return InvalidInputError("'" + path + "': " + problem); };
  if (!markup.is_object() || !markup.contains("type") || !markup["type"].is_string())
  {
    throw fail("the markup has no type");
  }
  auto node = vtkSmartPointer<vtkTubularMarkupsNode>::New();
  node->SetMarkupType(markup["type"].get<std::string>().c_str());
  const auto text = [&](const json& object, const char* key, const std::string& fallback)
  {
    if (!object.contains(key) || object[key].is_null())
    {
      return fallback;
    }
    if (!object[key].is_string())
    {
      throw fail(std::string("the markup's '") + key + "' is a " + object[key].type_name() +
                 " where text belongs");
    }
    return object[key].get<std::string>();
  };
  node->SetName(text(markup, "name", "").c_str());
  const std::string space = text(markup, "coordinateSystem", "LPS");
  if (space != "LPS" && space != "RAS")
  {
    throw fail("unknown coordinate system '" + space + "'");
  }
  const double flip = space == "LPS" ? -1.0 : 1.0;
  if (markup.contains("controlPoints") && !markup["controlPoints"].is_array())
  {
    throw fail("the markup's controlPoints are not a list");
  }
  int index = 0;
  for (const json& point : markup.value("controlPoints", json::array()))
  {
    const std::string where = "control point " + std::to_string(index++);
    if (!point.is_object())
    {
      throw fail(where + " is not an object");
    }
    if (!point.contains("position"))
    {
      continue; // a control point without a position is undefined; Slicer allows it
    }
    const json& p = point["position"];
    if (!p.is_array() || p.size() != 3 || !p[0].is_number() || !p[1].is_number() ||
        !p[2].is_number())
    {
      throw fail(where + " has a position that is not three numbers");
    }
    const double x = p[0].get<double>(), y = p[1].get<double>(), z = p[2].get<double>();
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
    {
      throw fail(where + " has a position that is not finite");
    }
    const int added =
        node->AddControlPoint(flip * x, flip * y, z, text(point, "label", "").c_str());
    node->SetNthControlPointDescription(added, text(point, "description", "").c_str());
  }
  return node;
}

} // namespace tubular
