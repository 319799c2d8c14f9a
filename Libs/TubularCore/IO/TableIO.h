#pragma once

#include <vtkSmartPointer.h>

#include <string>
#include <vector>

class vtkTable;

namespace tubular
{

/// Writes a table as CSV: a header row of column names, then one row per table row; numbers
/// with 17 significant digits (they read back bit for bit), text quoted when needed. Atomic.
void writeCsv(vtkTable* table, const std::string& path);

/// Reads a CSV table. `columnTypes` may give a VTK array type per column ("double", "int",
/// "string", ...); columns without one become double when every cell is a number, else string.
/// Throws InvalidInputError naming the file.
vtkSmartPointer<vtkTable> readCsv(const std::string& path,
                                  const std::vector<std::string>& columnTypes = {});

/// The VTK type name of each column ("double", "int", "string", ...), for readCsv().
std::vector<std::string> tableColumnTypes(vtkTable* table);

} // namespace tubular
