#pragma once

// Small pieces shared by the commands that write reports: numbers as text and Eigen values as
// VTK arrays.

#include <vtkDoubleArray.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>

#include <Eigen/Core>

#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

namespace tubular
{

/// `v` with `digits` digits after the point ("0.4170").
inline std::string fixedNumber(double v, int digits = 4)
{
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << v;
  return out.str();
}

/// `v` with 10 significant digits, for tables that are read back.
inline std::string csvNumber(double v)
{
  std::ostringstream out;
  out << std::setprecision(10) << v;
  return out.str();
}

/// A double array named `name`: one tuple per row of `values`, one component per column.
inline vtkSmartPointer<vtkDoubleArray> doubleArray(const char* name, const Eigen::MatrixXd& values)
{
  auto a = vtkSmartPointer<vtkDoubleArray>::New();
  a->SetName(name);
  a->SetNumberOfComponents(static_cast<int>(values.cols()));
  a->SetNumberOfTuples(values.rows());
  for (Eigen::Index r = 0; r < values.rows(); ++r)
  {
    for (Eigen::Index c = 0; c < values.cols(); ++c)
    {
      a->SetComponent(r, static_cast<int>(c), values(r, c));
    }
  }
  return a;
}

/// A string array named `name` holding `values`.
inline vtkSmartPointer<vtkStringArray> stringArray(const char* name,
                                                   const std::vector<std::string>& values)
{
  auto a = vtkSmartPointer<vtkStringArray>::New();
  a->SetName(name);
  for (const std::string& v : values)
  {
    a->InsertNextValue(v);
  }
  return a;
}

/// `text` with <, >, & and " written as HTML entities.
inline std::string htmlEscaped(const std::string& text)
{
  std::string out;
  for (char c : text)
  {
    switch (c)
    {
    case '<':
      out += "&lt;";
      break;
    case '>':
      out += "&gt;";
      break;
    case '&':
      out += "&amp;";
      break;
    case '"':
      out += "&quot;";
      break;
    default:
      out += c;
    }
  }
  return out;
}

} // namespace tubular
