#include "Scene/ParameterValues.h"

#include "Core/Errors.h"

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

} // namespace tubular
