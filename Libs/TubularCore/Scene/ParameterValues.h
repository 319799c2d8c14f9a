#pragma once

// Reading the string values of parameter nodes, shared by the module logics.

#include <string>
#include <vector>

class vtkTubularParameterNode;

namespace tubular
{

/// The numbers of a list separated by commas, semicolons or spaces ("" gives none). Throws
/// InvalidInputError naming the parameter `what` when the text is not a list of numbers or,
/// with `expected` > 0, does not hold exactly that many.
std::vector<double> parseNumbers(const char* text, const char* what, size_t expected = 0);

/// "true", "1", "yes" and "on" are true; anything else (or nullptr) is false.
bool parseBoolean(const char* text);

/// The setting `name` of `parameters` as a number in [low, high], or `fallback` when it is unset
/// or empty. Throws InvalidInputError naming the setting when it is not a number or out of range.
double parameterNumber(vtkTubularParameterNode* parameters, const char* name, double fallback,
                       double low, double high);

/// The same for a whole number.
int parameterInteger(vtkTubularParameterNode* parameters, const char* name, int fallback, int low,
                     int high);

} // namespace tubular
