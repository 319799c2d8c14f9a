#include "IO/TableIO.h"

#include "Core/Errors.h"
#include "IO/AtomicFile.h"
#include "IO/FileProblem.h"

#include <vtkAbstractArray.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkStringArray.h>
#include <vtkTable.h>
#include <vtkType.h>
#include <vtkVariant.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace tubular
{

namespace
{

std::string quoted(const std::string& text)
{
  if (text.find_first_of(",\"\n") == std::string::npos)
  {
    return text;
  }
  std::string result = "\"";
  for (char c : text)
  {
    result += c == '"' ? std::string("\"\"") : std::string(1, c);
  }
  return result + "\"";
}

// Splits one CSV record (no embedded newlines).
std::vector<std::string> fields(const std::string& line)
{
  std::vector<std::string> cells(1);
  bool inQuotes = false;
  for (size_t i = 0; i < line.size(); ++i)
  {
    const char c = line[i];
    if (inQuotes)
    {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"')
      {
        cells.back() += '"';
        ++i;
      }
      else if (c == '"')
      {
        inQuotes = false;
      }
      else
      {
        cells.back() += c;
      }
    }
    else if (c == '"')
    {
      inQuotes = true;
    }
    else if (c == ',')
    {
      cells.emplace_back();
    }
    else if (c != '\r')
    {
      cells.back() += c;
    }
  }
  return cells;
}

bool isNumber(const std::string& text, double& value)
{
  if (text.empty())
  {
    return false;
  }
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  return end && *end == '\0';
}

// The VTK numeric type whose arrays call themselves `name` (as GetDataTypeAsString() does).
int numericType(const std::string& name)
{
  for (int type : {VTK_CHAR, VTK_SIGNED_CHAR, VTK_UNSIGNED_CHAR, VTK_SHORT, VTK_UNSIGNED_SHORT,
                   VTK_INT, VTK_UNSIGNED_INT, VTK_LONG, VTK_UNSIGNED_LONG, VTK_LONG_LONG,
                   VTK_UNSIGNED_LONG_LONG, VTK_ID_TYPE, VTK_FLOAT, VTK_DOUBLE})
  {
    vtkSmartPointer<vtkDataArray> probe;
    probe.TakeReference(vtkDataArray::CreateDataArray(type));
    if (probe && name == probe->GetDataTypeAsString())
    {
      return type;
    }
  }
  return -1;
}

} // namespace

std::vector<std::string> tableColumnTypes(vtkTable* table)
{
  std::vector<std::string> types;
  for (vtkIdType c = 0; c < table->GetNumberOfColumns(); ++c)
  {
    types.push_back(table->GetColumn(c)->GetDataTypeAsString());
  }
  return types;
}

void writeCsv(vtkTable* table, const std::string& path)
{
  std::ostringstream out;
  {
    out.precision(17);
    const vtkIdType columns = table->GetNumberOfColumns();
    for (vtkIdType c = 0; c < columns; ++c)
    {
      out << (c ? "," : "") << quoted(table->GetColumnName(c) ? table->GetColumnName(c) : "");
    }
    out << "\n";
    for (vtkIdType r = 0; r < table->GetNumberOfRows(); ++r)
    {
      for (vtkIdType c = 0; c < columns; ++c)
      {
        vtkAbstractArray* column = table->GetColumn(c);
        out << (c ? "," : "");
        if (auto* numbers = vtkDataArray::SafeDownCast(column))
        {
          out << numbers->GetComponent(r, 0);
        }
        else
        {
          out << quoted(column->GetVariantValue(r).ToString());
        }
      }
      out << "\n";
    }
  }
  writeFileAtomically(path, {out.str()});
}

vtkSmartPointer<vtkTable> readCsv(const std::string& path,
                                  const std::vector<std::string>& columnTypes)
{
  requireReadable(path);
  std::ifstream in(path);
  if (!in)
  {
    throw InvalidInputError("'" + path + "': cannot be read");
  }
  std::string line;
  if (!std::getline(in, line))
  {
    throw InvalidInputError("'" + path + "': the file is empty");
  }
  const std::vector<std::string> names = fields(line);
  std::vector<std::vector<std::string>> rows;
  int number = 1;
  while (std::getline(in, line))
  {
    ++number;
    if (line.empty())
    {
      continue;
    }
    rows.push_back(fields(line));
    if (rows.back().size() != names.size())
    {
      throw InvalidInputError("'" + path + "': line " + std::to_string(number) + " has " +
                              std::to_string(rows.back().size()) + " fields, the header " +
                              std::to_string(names.size()));
    }
  }
  auto table = vtkSmartPointer<vtkTable>::New();
  for (size_t c = 0; c < names.size(); ++c)
  {
    std::string type = c < columnTypes.size() ? columnTypes[c] : "";
    if (type.empty())
    {
      double value;
      bool numeric = true;
      for (const auto& row : rows)
      {
        numeric = numeric && isNumber(row[c], value);
      }
      type = numeric ? "double" : "string";
    }
    vtkSmartPointer<vtkAbstractArray> column;
    if (type == "string")
    {
      column = vtkSmartPointer<vtkStringArray>::New();
    }
    else
    {
      const int numeric = numericType(type);
      if (numeric < 0)
      {
        throw InvalidInputError("'" + path + "': unknown column type '" + type + "'");
      }
      column.TakeReference(vtkDataArray::CreateDataArray(numeric));
    }
    column->SetName(names[c].c_str());
    column->SetNumberOfTuples(static_cast<vtkIdType>(rows.size()));
    for (size_t r = 0; r < rows.size(); ++r)
    {
      if (auto* numbers = vtkDataArray::SafeDownCast(column))
      {
        double value;
        if (!isNumber(rows[r][c], value))
        {
          throw InvalidInputError("'" + path + "': '" + rows[r][c] + "' in column '" + names[c] +
                                  "' is not a number");
        }
        numbers->SetComponent(static_cast<vtkIdType>(r), 0, value);
      }
      else
      {
        vtkStringArray::SafeDownCast(column)->SetValue(static_cast<vtkIdType>(r), rows[r][c]);
      }
    }
    table->AddColumn(column);
  }
  return table;
}

} // namespace tubular
