// Checks markups files written by the project against the structure that Slicer's markups
// schema (markups-schema-v1.0.3.json) prescribes: required keys, value types, enumerations and
// fixed array lengths. The rules below are transcribed as facts from that schema; the checker
// is independent of the writer, and is itself tested on documents that break each rule.

#include "IO/MarkupsIO.h"
#include "Scene/vtkTubularMarkupsNode.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <string>
#include <unistd.h>
#include <vector>

using namespace tubular;
using json = nlohmann::json;

namespace
{

using Problems = std::vector<std::string>;

void requireType(const json& object, const std::string& key, json::value_t type,
                 const std::string& where, Problems& problems)
{
  if (!object.contains(key))
  {
    return;
  }
  const json& value = object[key];
  const bool ok = type == json::value_t::number_float ? value.is_number() : value.type() == type;
  if (!ok)
  {
    problems.push_back(where + "." + key + " has the wrong type");
  }
}

void requireEnum(const json& object, const std::string& key, const std::set<std::string>& allowed,
                 const std::string& where, Problems& problems)
{
  if (object.contains(key) &&
      (!object[key].is_string() || !allowed.count(object[key].get<std::string>())))
  {
    problems.push_back(where + "." + key + " is not one of the allowed values");
  }
}

void requireNumbers(const json& object, const std::string& key, size_t count,
                    const std::string& where, Problems& problems, double low = -HUGE_VAL,
                    double high = HUGE_VAL)
{
  if (!object.contains(key))
  {
    return;
  }
  const json& value = object[key];
  bool ok = value.is_array() && value.size() == count;
  for (size_t i = 0; ok && i < value.size(); ++i)
  {
    ok = value[i].is_number() && value[i].get<double>() >= low && value[i].get<double>() <= high;
  }
  if (!ok)
  {
    problems.push_back(where + "." + key + " is not an array of " + std::to_string(count) +
                       " numbers in range");
  }
}

/// Every way `document` departs from the markups schema's structure (empty when it conforms).
Problems schemaProblems(const json& document)
{
  Problems problems;
  if (!document.is_object())
  {
    return {"the document is not an object"};
  }
  for (const char* key : {"@schema", "markups"})
  {
    if (!document.contains(key))
    {
      problems.push_back(std::string("missing required key ") + key);
    }
  }
  requireType(document, "@schema", json::value_t::string, "document", problems);
  if (document.contains("@schema") && document["@schema"].is_string() &&
      !std::regex_match(
          document["@schema"].get<std::string>(),
          std::regex(".*markups-schema-v1\\.[0-9]+\\.[0-9]+\\.json#*$", std::regex::icase)))
  {
    problems.push_back("@schema does not name a markups schema v1.x.y");
  }
  requireType(document, "markups", json::value_t::array, "document", problems);
  if (!document.contains("markups") || !document["markups"].is_array())
  {
    return problems;
  }
  for (size_t m = 0; m < document["markups"].size(); ++m)
  {
    const json& markup = document["markups"][m];
    const std::string where = "markups[" + std::to_string(m) + "]";
    if (!markup.is_object())
    {
      problems.push_back(where + " is not an object");
      continue;
    }
    if (!markup.contains("type"))
    {
      problems.push_back(where + " has no type");
    }
    requireEnum(markup, "type",
                {"Fiducial", "Line", "Angle", "Curve", "ClosedCurve", "Plane", "ROI"}, where,
                problems);
    requireEnum(markup, "coordinateSystem", {"LPS", "RAS"}, where, problems);
    if (markup.contains("coordinateUnits"))
    {
      const json& units = markup["coordinateUnits"];
      const bool asString = units.is_string() && (units == "mm" || units == "um");
      bool asCode = units.is_array() && units.size() == 3;
      for (size_t i = 0; asCode && i < 3; ++i)
      {
        asCode = units[i].is_string();
      }
      if (!asString && !asCode)
      {
        problems.push_back(where + ".coordinateUnits is neither mm/um nor a 3-string code");
      }
    }
    for (const char* key : {"name", "labelFormat", "roiType", "planeType", "sizeMode"})
    {
      requireType(markup, key, json::value_t::string, where, problems);
    }
    for (const char* key : {"locked", "fixedNumberOfControlPoints"})
    {
      requireType(markup, key, json::value_t::boolean, where, problems);
    }
    for (const auto& [key, count] :
         std::vector<std::pair<const char*, size_t>>{{"center", 3},
                                                     {"normal", 3},
                                                     {"size", 3},
                                                     {"planeBounds", 4},
                                                     {"objectToBase", 16},
                                                     {"baseToNode", 16},
                                                     {"orientation", 9}})
    {
      requireNumbers(markup, key, count, where, problems);
    }
    requireType(markup, "controlPoints", json::value_t::array, where, problems);
    if (markup.contains("controlPoints") && markup["controlPoints"].is_array())
    {
      for (size_t c = 0; c < markup["controlPoints"].size(); ++c)
      {
        const json& point = markup["controlPoints"][c];
        const std::string at = where + ".controlPoints[" + std::to_string(c) + "]";
        if (!point.is_object())
        {
          problems.push_back(at + " is not an object");
          continue;
        }
        for (const char* key : {"id", "label", "description", "associatedNodeID"})
        {
          requireType(point, key, json::value_t::string, at, problems);
        }
        for (const char* key : {"selected", "locked", "visibility"})
        {
          requireType(point, key, json::value_t::boolean, at, problems);
        }
        requireNumbers(point, "position", 3, at, problems);
        requireNumbers(point, "orientation", 9, at, problems);
        requireEnum(point, "positionStatus", {"undefined", "preview", "defined"}, at, problems);
      }
    }
    requireType(markup, "display", json::value_t::object, where, problems);
    if (markup.contains("display") && markup["display"].is_object())
    {
      const json& display = markup["display"];
      const std::string at = where + ".display";
      requireType(display, "visibility", json::value_t::boolean, at, problems);
      requireNumbers(display, "color", 3, at, problems, 0.0, 1.0);
      requireNumbers(display, "selectedColor", 3, at, problems, 0.0, 1.0);
      requireNumbers(display, "activeColor", 3, at, problems, 0.0, 1.0);
      if (display.contains("opacity") &&
          (!display["opacity"].is_number() || display["opacity"] < 0.0 || display["opacity"] > 1.0))
      {
        problems.push_back(at + ".opacity is not a number in [0, 1]");
      }
    }
  }
  return problems;
}

std::string scratch(const std::string& name)
{
  return (std::filesystem::temp_directory_path() /
          ("tubular-schema-" + std::to_string(getpid()) + "-" + name))
      .string();
}

json readJson(const std::string& path)
{
  std::ifstream in(path);
  return json::parse(in);
}

vtkSmartPointer<vtkTubularMarkupsNode> samplePoints(const char* type)
{
  auto node = vtkSmartPointer<vtkTubularMarkupsNode>::New();
  node->SetName("Centreline");
  node->SetMarkupType(type);
  node->AddControlPoint(1.0, 2.0, 3.0, "P-1");
  node->AddControlPoint(-4.5, 0.25, 7.0, "P-2");
  return node;
}

} // namespace

TEST(MarkupsSchema, TheCheckerCatchesEachKindOfDeparture)
{
  const json valid = json::parse(R"({"@schema": "x/markups-schema-v1.0.3.json#",
      "markups": [{"type": "Fiducial", "coordinateSystem": "LPS", "coordinateUnits": ["mm", "UCUM", "millimeter"],
                   "controlPoints": [{"id": "1", "position": [1, 2, 3], "positionStatus": "defined"}],
                   "display": {"opacity": 0.5, "color": [0.4, 1.0, 1.0]}}]})");
  EXPECT_TRUE(schemaProblems(valid).empty());

  const std::vector<std::pair<json::json_pointer, json>> breaks = {
      {json::json_pointer("/@schema"), "markups.json"},
      {json::json_pointer("/markups/0/type"), "Point"},
      {json::json_pointer("/markups/0/coordinateSystem"), "XYZ"},
      {json::json_pointer("/markups/0/coordinateUnits"), "cm"},
      {json::json_pointer("/markups/0/controlPoints/0/position"), json::array({1, 2})},
      {json::json_pointer("/markups/0/controlPoints/0/id"), 1},
      {json::json_pointer("/markups/0/controlPoints/0/positionStatus"), "placed"},
      {json::json_pointer("/markups/0/controlPoints/0/selected"), "yes"},
      {json::json_pointer("/markups/0/display/color"), json::array({0.4, 2.0, 1.0})},
      {json::json_pointer("/markups/0/display/opacity"), 1.5},
      {json::json_pointer("/markups/0/orientation"), json::array({1, 0, 0})}};
  for (const auto& [pointer, value] : breaks)
  {
    json broken = valid;
    broken[pointer] = value;
    EXPECT_FALSE(schemaProblems(broken).empty()) << pointer.to_string();
  }
  for (const char* key : {"@schema", "markups"})
  {
    json broken = valid;
    broken.erase(key);
    EXPECT_FALSE(schemaProblems(broken).empty()) << key;
  }
  json untyped = valid;
  untyped["markups"][0].erase("type");
  EXPECT_FALSE(schemaProblems(untyped).empty());
}

TEST(MarkupsSchema, WrittenFilesConformAndHoldTheRequestedCoordinateSystem)
{
  for (const char* type : {"Fiducial", "Curve"})
  {
    for (const CoordinateSystem space : {CoordinateSystem::LPS, CoordinateSystem::RAS})
    {
      const std::string path = scratch(std::string(type) + ".mrk.json");
      writeMarkups(samplePoints(type), path, space);
      const json document = readJson(path);
      const Problems problems = schemaProblems(document);
      EXPECT_TRUE(problems.empty()) << type << ": " << (problems.empty() ? "" : problems.front());

      // The writer must say which system it used, and the numbers must be in that system.
      const json& markup = document["markups"][0];
      ASSERT_TRUE(markup.contains("coordinateSystem"));
      const bool lps = space == CoordinateSystem::LPS;
      EXPECT_EQ(markup["coordinateSystem"], lps ? "LPS" : "RAS");
      EXPECT_EQ(markup["type"], type);
      ASSERT_EQ(markup["controlPoints"].size(), 2u);
      const json& position = markup["controlPoints"][1]["position"];
      EXPECT_DOUBLE_EQ(position[0].get<double>(), lps ? 4.5 : -4.5);
      EXPECT_DOUBLE_EQ(position[1].get<double>(), lps ? -0.25 : 0.25);
      EXPECT_DOUBLE_EQ(position[2].get<double>(), 7.0);

      // Reading back gives the node's RAS positions whichever system the file used.
      vtkSmartPointer<vtkTubularMarkupsNode> back = readMarkups(path);
      double p[3];
      back->GetNthControlPointPosition(1, p);
      EXPECT_DOUBLE_EQ(p[0], -4.5);
      EXPECT_DOUBLE_EQ(p[1], 0.25);
      EXPECT_DOUBLE_EQ(p[2], 7.0);
      std::filesystem::remove(path);
    }
  }
}
