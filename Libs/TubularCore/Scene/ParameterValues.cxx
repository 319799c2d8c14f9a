#include "Scene/ParameterValues.h"

#include "Core/Errors.h"
#include "Scene/vtkTubularParameterNode.h"

#include <cmath>

#include <sstream>

namespace tubular
{

std::vector<double> parseNumbers(const char* text, const char* what, size_t expected)
{
  std::vector<double> numbers;
  if (!text || !*text)
  {
    return numbers;
  }
  std::string list = text;
  for (char& c : list)
  {
    if (c == ',' || c == ';')
    {
      c = ' ';
    }
  }
  std::istringstream in(list);
  double value;
  while (in >> value)
  {
    numbers.push_back(value);
  }
  if (!in.eof() || (expected && numbers.size() != expected))
  {
    throw InvalidInputError(std::string("parameter ") + what + " expects " +
                            (expected ? std::to_string(expected) + " numbers" : "numbers") +
                            ", got '" + text + "'");
  }
  return numbers;
}

bool parseBoolean(const char* text)
{
  const std::string value = text ? text : "";
  return value == "true" || value == "1" || value == "yes" || value == "on";
}

double parameterNumber(vtkTubularParameterNode* parameters, const char* name, double fallback,
                       double low, double high)
{
  const char* text = parameters ? parameters->GetParameter(name) : nullptr;
  if (!text || !*text)
  {
    return fallback;
  }
  const double v = parseNumbers(text, name, 1)[0];
  if (!(v >= low && v <= high))
  {
    std::ostringstream out;
    out << "the setting " << name << " = " << text << " is outside [" << low << ", " << high << "]";
    throw InvalidInputError(out.str());
  }
  return v;
}

int parameterInteger(vtkTubularParameterNode* parameters, const char* name, int fallback, int low,
                     int high)
{
  const double v = parameterNumber(parameters, name, fallback, low, high);
  if (v != std::floor(v))
  {
    throw InvalidInputError(std::string("the setting ") + name + " must be a whole number");
  }
  return static_cast<int>(v);
}

} // namespace tubular
