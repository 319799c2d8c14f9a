#include "SSMSubjects.h"

#include "Core/Errors.h"
#include "IO/FileProblem.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace fs = std::filesystem;

namespace tubular::ssm
{

namespace
{

std::string lower(std::string s)
{
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

std::string trim(const std::string& s)
{
  const auto begin = s.find_first_not_of(" \t\r\n");
  if (begin == std::string::npos)
  {
    return "";
  }
  return s.substr(begin, s.find_last_not_of(" \t\r\n") - begin + 1);
}

bool endsWith(const std::string& s, const std::string& tail)
{
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// The subject id and kind of a file name, or "" for a file that is no subject.
std::string subjectId(const std::string& name, bool& image)
{
  const std::string l = lower(name);
  for (const char* e : {".nii.gz", ".nrrd", ".nhdr", ".nii", ".mha", ".mhd"})
  {
    if (endsWith(l, e))
    {
      image = true;
      return name.substr(0, name.size() - std::string(e).size());
    }
  }
  for (const char* e : {".vtk", ".vtp", ".stl", ".ply", ".obj"})
  {
    if (endsWith(l, e))
    {
      image = false;
      return name.substr(0, name.size() - std::string(e).size());
    }
  }
  return "";
}

// One line of CSV (quotes, "" inside quotes) or TSV.
std::vector<std::string> splitRow(const std::string& line, char separator)
{
  std::vector<std::string> cells;
  std::string cell;
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i)
  {
    const char c = line[i];
    if (quoted)
    {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"')
      {
        cell += '"';
        ++i;
      }
      else if (c == '"')
      {
        quoted = false;
      }
      else
      {
        cell += c;
      }
    }
    else if (c == '"')
    {
      quoted = true;
    }
    else if (c == separator)
    {
      cells.push_back(trim(cell));
      cell.clear();
    }
    else
    {
      cell += c;
    }
  }
  cells.push_back(trim(cell));
  return cells;
}

Eigen::Vector3d lpsPointToRas(const std::string& text, const std::string& where)
{
  std::string s = text;
  std::replace_if(
      s.begin(), s.end(), [](char c) { return c == ',' || c == ';'; }, ' ');
  std::istringstream in(s);
  Eigen::Vector3d p;
  std::string rest;
  if (!(in >> p(0) >> p(1) >> p(2)) || (in >> rest) || !p.allFinite())
  {
    throw InvalidInputError(where + ": '" + text +
                            "' is not a point (give three numbers in LPS mm, "
                            "e.g. \"-12.5 40 103\")");
  }
  return Eigen::Vector3d(-p(0), -p(1), p(2));
}

} // namespace

std::map<std::string, TableRow> readSubjectTable(const std::string& path)
{
  std::error_code error;
  if (fs::is_directory(path, error))
  {
    throw InvalidInputError("subject table '" + path + "' is a folder; give the table's file");
  }
  requireReadable(path, PathKind::File, "subject table");
  std::ifstream in(path, std::ios::binary);
  if (!in)
  {
    throw InvalidInputError("subject table '" + path + "': cannot be read");
  }
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (text.size() >= 3 && text.compare(0, 3, "\xEF\xBB\xBF") == 0)
  {
    text.erase(0, 3); // a UTF-8 byte order mark, as spreadsheets write
  }
  std::istringstream lines(text);
  std::string line;
  std::vector<std::string> header;
  char separator = lower(path).size() > 4 && endsWith(lower(path), ".tsv") ? '\t' : ',';
  std::map<std::string, TableRow> rows;
  int number = 0;
  while (std::getline(lines, line))
  {
    ++number;
    if (trim(line).empty() || trim(line)[0] == '#')
    {
      continue;
    }
    if (header.empty())
    {
      if (separator == ',' && line.find('\t') != std::string::npos &&
          line.find(',') == std::string::npos)
      {
        separator = '\t';
      }
      for (const auto& name : splitRow(line, separator))
      {
        header.push_back(lower(name));
      }
      if (std::find(header.begin(), header.end(), "id") == header.end())
      {
        throw InvalidInputError("subject table '" + path +
                                "': the header has no column 'id' (columns: id, side, "
                                "group, pair, age, first_end, second_end)");
      }
      continue;
    }
    const auto cells = splitRow(line, separator);
    if (cells.size() > header.size())
    {
      throw InvalidInputError("subject table '" + path + "', line " + std::to_string(number) +
                              ": " + std::to_string(cells.size()) + " cells for " +
                              std::to_string(header.size()) +
                              " columns (quote points that contain commas)");
    }
    TableRow row;
    row.line = number;
    for (size_t c = 0; c < cells.size(); ++c)
    {
      row.cells[header[c]] = cells[c];
    }
    const std::string id = row.cells["id"];
    if (id.empty())
    {
      throw InvalidInputError("subject table '" + path + "', line " + std::to_string(number) +
                              ": no id");
    }
    if (!rows.emplace(id, row).second)
    {
      throw InvalidInputError("subject table '" + path + "', line " + std::to_string(number) +
                              ": subject '" + id + "' appears twice");
    }
  }
  if (header.empty())
  {
    throw InvalidInputError("subject table '" + path + "' is empty");
  }
  return rows;
}

namespace
{

void applyRow(SubjectRecord& s, const TableRow& row, const std::string& table)
{
  const std::string where = "subject table '" + table + "', line " + std::to_string(row.line);
  const auto cell = [&](const std::string& name)
  {
    const auto it = row.cells.find(name);
    return it == row.cells.end() ? std::string() : it->second;
  };
  const std::string side = lower(cell("side"));
  if (side == "l" || side == "left")
  {
    s.side = 'L';
  }
  else if (side == "r" || side == "right" || side.empty())
  {
    s.side = 'R';
  }
  else
  {
    throw InvalidInputError(where + ", column side: '" + cell("side") + "' is neither L nor R");
  }
  s.group = cell("group");
  s.pair = cell("pair");
  s.age = cell("age");
  if (!s.age.empty())
  {
    char* end = nullptr;
    const double age = std::strtod(s.age.c_str(), &end);
    if (end == s.age.c_str() || *end != '\0' || !std::isfinite(age) || age < 0.0)
    {
      throw InvalidInputError(where + ", column age: '" + s.age + "' is not an age");
    }
  }
  if (!cell("first_end").empty())
  {
    s.firstEnd = lpsPointToRas(cell("first_end"), where + ", column first_end");
  }
  if (!cell("second_end").empty())
  {
    s.secondEnd = lpsPointToRas(cell("second_end"), where + ", column second_end");
  }
  if (s.secondEnd && !s.firstEnd)
  {
    throw InvalidInputError(where + ": second_end is given without first_end");
  }
}

} // namespace

SubjectList discoverSubjects(const std::string& folder, const std::string& table,
                             const std::string& skipFolder)
{
  std::error_code error;
  if (!fs::is_directory(folder, error))
  {
    throw InvalidInputError("input folder '" + folder + "': " +
                            (fs::exists(folder, error) ? "is not a folder" : "no such folder"));
  }
  SubjectList list;
  std::map<std::string, SubjectRecord> found;
  std::vector<fs::directory_entry> entries;
  for (const auto& entry : fs::directory_iterator(folder, error))
  {
    entries.push_back(entry);
  }
  if (error)
  {
    throw InvalidInputError("input folder '" + folder + "': cannot be listed (" + error.message() +
                            ")");
  }
  std::sort(entries.begin(), entries.end(),
            [](const auto& a, const auto& b) { return a.path().filename() < b.path().filename(); });
  const std::string tableName = table.empty() ? "" : fs::path(table).filename().string();
  const std::string skipName =
      skipFolder.empty() ? "" : fs::absolute(skipFolder).lexically_normal().filename().string();
  for (const auto& entry : entries)
  {
    const std::string name = entry.path().filename().string();
    if (name.empty() || name[0] == '.')
    {
      continue;
    }
    SubjectRecord s;
    if (entry.is_directory(error))
    {
      // The output folder, and what its runs stage beside it, are no subjects.
      if (!skipFolder.empty() &&
          (fs::equivalent(entry.path(), skipFolder, error) ||
           name.rfind(skipName + ".partial-", 0) == 0 || name.rfind(skipName + ".old-", 0) == 0))
      {
        continue;
      }
      s.id = name;
      s.image = true;
    }
    else if (!entry.is_regular_file(error))
    {
      // A FIFO, a device, a dangling link or a link loop: never read (it could block for ever).
      list.unreadable.push_back(name);
      continue;
    }
    else
    {
      s.id = subjectId(name, s.image);
      if (s.id.empty())
      {
        const std::string l = lower(name);
        if (l != "subjects.csv" && name != tableName)
        {
          list.ignored.push_back(name);
        }
        continue;
      }
    }
    s.path = entry.path().string();
    if (found.count(s.id))
    {
      throw InvalidInputError("input folder '" + folder + "': two files are subject '" + s.id +
                              "' (" + fs::path(found[s.id].path).filename().string() + " and " +
                              name + "); keep one per subject");
    }
    found[s.id] = s;
  }
  list.tablePath = table;
  if (list.tablePath.empty() && fs::is_regular_file(fs::path(folder) / "subjects.csv", error))
  {
    list.tablePath = (fs::path(folder) / "subjects.csv").string();
  }
  if (!list.tablePath.empty())
  {
    const std::map<std::string, TableRow> rows = readSubjectTable(list.tablePath);
    for (const auto& [id, row] : rows)
    {
      auto it = found.find(id);
      if (it == found.end())
      {
        list.missing.push_back(id);
        continue;
      }
      applyRow(it->second, row, list.tablePath);
    }
    // The table is the list of subjects: a file it does not name is left out (and named), so
    // that a left bone is never modelled unmirrored for a missing row.
    for (auto it = found.begin(); it != found.end();)
    {
      if (!rows.count(it->first))
      {
        list.notInTable.push_back(fs::path(it->second.path).filename().string());
        it = found.erase(it);
      }
      else
      {
        ++it;
      }
    }
  }
  for (auto& [id, s] : found)
  {
    list.subjects.push_back(s);
  }
  return list;
}

SubjectRecord subjectFromPath(const std::string& path, char side)
{
  std::error_code error;
  if (side != 'L' && side != 'R')
  {
    throw InvalidInputError("side must be L or R");
  }
  requireReadable(path, PathKind::FileOrFolder, "subject");
  SubjectRecord s;
  s.path = path;
  s.side = side;
  const std::string name = fs::path(path).filename().string();
  if (fs::is_directory(path, error))
  {
    s.id = name;
    s.image = true;
    return s;
  }
  s.id = subjectId(name, s.image);
  if (s.id.empty())
  {
    throw InvalidInputError("'" + path +
                            "' is not a subject: give a label map, CT volume or "
                            "surface (.nrrd .nii .nii.gz .mha .mhd .vtk .vtp .stl .ply .obj)");
  }
  return s;
}

} // namespace tubular::ssm
