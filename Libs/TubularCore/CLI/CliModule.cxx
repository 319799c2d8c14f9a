#include "CLI/CliModule.h"

#include "Core/Errors.h"
#include "IO/AtomicFile.h"

#include <vtkSmartPointer.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLUtilities.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <ostream>
#include <sstream>
#include <stdexcept>

namespace tubular::cli
{

namespace
{

const std::vector<std::string> kValueTags = {"integer",
                                             "float",
                                             "double",
                                             "boolean",
                                             "string",
                                             "integer-vector",
                                             "float-vector",
                                             "double-vector",
                                             "string-vector",
                                             "integer-enumeration",
                                             "float-enumeration",
                                             "double-enumeration",
                                             "string-enumeration",
                                             "point",
                                             "point-vector",
                                             "pointfile",
                                             "region",
                                             "file",
                                             "directory",
                                             "image",
                                             "geometry",
                                             "transform",
                                             "table",
                                             "measurement"};

std::string childText(vtkXMLDataElement* element, const char* name)
{
  vtkXMLDataElement* child = element->FindNestedElementWithName(name);
  if (!child || !child->GetCharacterData())
  {
    return "";
  }
  std::string text = child->GetCharacterData();
  const auto first = text.find_first_not_of(" \t\r\n");
  const auto last = text.find_last_not_of(" \t\r\n");
  return first == std::string::npos ? "" : text.substr(first, last - first + 1);
}

std::vector<std::string> split(const std::string& text, char separator)
{
  std::vector<std::string> parts;
  std::stringstream in(text);
  std::string part;
  while (std::getline(in, part, separator))
  {
    parts.push_back(part);
  }
  return parts;
}

bool parseNumber(const std::string& text, double& value)
{
  if (text.empty())
  {
    return false;
  }
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  return end && *end == '\0' && std::isfinite(value);
}

// A whole decimal integer that fits in an int.
bool parseInteger(const std::string& text, long& value)
{
  if (text.empty())
  {
    return false;
  }
  char* end = nullptr;
  errno = 0;
  value = std::strtol(text.c_str(), &end, 10);
  return end && *end == '\0' && errno != ERANGE && value >= INT_MIN && value <= INT_MAX;
}

std::string formatBound(double value)
{
  std::ostringstream out;
  out.precision(12);
  out << value;
  return out.str();
}

// Checks a value against its parameter's tag and constraints; returns an error phrase or "".
std::string checkValue(const CliParameter& p, const std::string& value)
{
  const bool integers = p.tag == "integer" || p.tag == "integer-vector";
  const bool numeric = integers || p.tag == "double" || p.tag == "float" ||
                       p.tag == "double-vector" || p.tag == "float-vector" || p.tag == "point";
  if (numeric)
  {
    const auto parts = split(value, ',');
    const size_t count = p.tag == "point" ? 3 : p.tag.find("-vector") == std::string::npos ? 1 : 0;
    const std::string expected = p.tag == "point" ? "a point x,y,z"
                                 : integers
                                     ? (count == 1 ? "an integer" : "comma-separated integers")
                                     : (count == 1 ? "a number" : "comma-separated numbers");
    if (parts.empty() || (count && parts.size() != count))
    {
      return "expects " + expected;
    }
    for (const auto& part : parts)
    {
      double number = 0.0;
      long integer = 0;
      const bool parsed = integers ? parseInteger(part, integer) : parseNumber(part, number);
      if (integers)
      {
        number = static_cast<double>(integer);
      }
      if (!parsed || (p.minimum && number < *p.minimum) || (p.maximum && number > *p.maximum))
      {
        // The range in the message: the constraints, and for integers what an int holds.
        const std::optional<double> low = p.minimum  ? p.minimum
                                          : integers ? std::optional<double>(INT_MIN)
                                                     : std::nullopt;
        const std::optional<double> high = p.maximum  ? p.maximum
                                           : integers ? std::optional<double>(INT_MAX)
                                                      : std::nullopt;
        double asNumber = 0.0;
        const bool outOfRange =
            parsed || (integers && parseNumber(part, asNumber) && asNumber == std::floor(asNumber));
        if (!outOfRange || (!low && !high))
        {
          return "expects " + expected;
        }
        return "expects " + expected +
               (low && high ? " from " + formatBound(*low) + " to " + formatBound(*high)
                : low       ? " of at least " + formatBound(*low)
                            : " of at most " + formatBound(*high));
      }
    }
  }
  if (p.tag.find("-enumeration") != std::string::npos &&
      std::find(p.elements.begin(), p.elements.end(), value) == p.elements.end())
  {
    std::string choices;
    for (const auto& e : p.elements)
    {
      choices += (choices.empty() ? "" : ", ") + e;
    }
    return "expects one of " + choices;
  }
  if (p.isPath() && value.empty())
  {
    return "expects a file name";
  }
  return "";
}

double secondsNow()
{
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

} // namespace

CliModule::CliModule(std::string xml) : xml_(std::move(xml))
{
  vtkSmartPointer<vtkXMLDataElement> root;
  root.TakeReference(vtkXMLUtilities::ReadElementFromString(xml_.c_str()));
  if (!root || std::string(root->GetName()) != "executable")
  {
    throw std::logic_error("the CLI description is not an <executable> XML document");
  }
  title_ = childText(root, "title");
  version_ = childText(root, "version");
  description_ = childText(root, "description");
  for (int g = 0; g < root->GetNumberOfNestedElements(); ++g)
  {
    vtkXMLDataElement* group = root->GetNestedElement(g);
    if (std::string(group->GetName()) != "parameters")
    {
      continue;
    }
    for (int i = 0; i < group->GetNumberOfNestedElements(); ++i)
    {
      vtkXMLDataElement* element = group->GetNestedElement(i);
      const std::string tag = element->GetName();
      if (std::find(kValueTags.begin(), kValueTags.end(), tag) == kValueTags.end())
      {
        continue; // label, description
      }
      CliParameter p;
      p.tag = tag;
      p.group = childText(group, "label");
      p.advanced = group->GetAttribute("advanced") &&
                   std::string(group->GetAttribute("advanced")) == "true";
      p.name = childText(element, "name");
      p.flag = childText(element, "flag");
      p.longflag = childText(element, "longflag");
      p.label = childText(element, "label");
      p.description = childText(element, "description");
      p.defaultValue = childText(element, "default");
      p.channel = childText(element, "channel");
      const std::string index = childText(element, "index");
      long position = -1;
      if (!index.empty() && !parseInteger(index, position))
      {
        throw std::logic_error("CLI parameter index '" + index + "' is not a number");
      }
      p.index = static_cast<int>(position);
      p.type = element->GetAttribute("type") ? element->GetAttribute("type") : "";
      p.coordinateSystem = element->GetAttribute("coordinateSystem")
                               ? element->GetAttribute("coordinateSystem")
                               : "";
      p.multiple = element->GetAttribute("multiple") &&
                   std::string(element->GetAttribute("multiple")) == "true";
      if (const char* extensions = element->GetAttribute("fileExtensions"))
      {
        p.fileExtensions = split(extensions, ',');
      }
      if (vtkXMLDataElement* constraints = element->FindNestedElementWithName("constraints"))
      {
        double bound = 0.0;
        if (parseNumber(childText(constraints, "minimum"), bound))
        {
          p.minimum = bound;
        }
        if (parseNumber(childText(constraints, "maximum"), bound))
        {
          p.maximum = bound;
        }
      }
      for (int k = 0; k < element->GetNumberOfNestedElements(); ++k)
      {
        vtkXMLDataElement* child = element->GetNestedElement(k);
        if (std::string(child->GetName()) == "element" && child->GetCharacterData())
        {
          p.elements.push_back(child->GetCharacterData());
        }
      }
      if (p.name.empty())
      {
        p.name = p.longflag;
      }
      if (p.name.empty() || (p.index >= 0 && (!p.flag.empty() || !p.longflag.empty())))
      {
        throw std::logic_error("CLI parameter '" + p.name + "' is badly described");
      }
      parameters_.push_back(p);
    }
  }
}

std::vector<const CliParameter*> CliModule::indexedParameters() const
{
  std::vector<const CliParameter*> indexed;
  for (const auto& p : parameters_)
  {
    if (p.index >= 0)
    {
      indexed.push_back(&p);
    }
  }
  std::sort(indexed.begin(), indexed.end(),
            [](const CliParameter* a, const CliParameter* b) { return a->index < b->index; });
  return indexed;
}

bool CliParameter::isPath() const
{
  return tag == "geometry" || tag == "image" || tag == "file" || tag == "directory" ||
         tag == "pointfile" || tag == "table" || tag == "transform";
}

const CliParameter& CliModule::parameter(const std::string& name) const
{
  for (const auto& p : parameters_)
  {
    if (p.name == name)
    {
      return p;
    }
  }
  throw std::logic_error("no CLI parameter named '" + name + "'");
}

bool CliModule::parse(int argc, const char* const* argv, std::ostream& out, std::ostream& err,
                      int& exitCode)
{
  const std::string program = argc > 0 ? argv[0] : "module";
  values_.clear();
  returnParameterFile_.clear();
  bool echo = false;
  std::vector<std::string> positional;
  const auto fail = [&](const std::string& message)
  {
    err << program << ": " << message << " (see '" << program << " --help')" << std::endl;
    exitCode = 2;
    return false;
  };
  for (int i = 1; i < argc; ++i)
  {
    const std::string argument = argv[i];
    if (argument == "--xml")
    {
      out << xml_;
      exitCode = 0;
      return false;
    }
    if (argument == "--help" || argument == "-h")
    {
      out << usage(program);
      exitCode = 0;
      return false;
    }
    if (argument == "--echo")
    {
      echo = true;
      continue;
    }
    if (argument == "--returnparameterfile" || argument == "--processinformationaddress")
    {
      if (i + 1 >= argc)
      {
        return fail(argument + " needs a value");
      }
      if (argument == "--returnparameterfile")
      {
        returnParameterFile_ = argv[i + 1];
      }
      ++i;
      continue;
    }
    if (argument.size() > 1 && argument[0] == '-' &&
        !std::isdigit(static_cast<unsigned char>(argument[1])) && argument[1] != '.')
    {
      const bool isLong = argument.rfind("--", 0) == 0;
      const std::string key = argument.substr(isLong ? 2 : 1);
      const auto found = std::find_if(parameters_.begin(), parameters_.end(),
                                      [&](const CliParameter& p)
                                      { return isLong ? p.longflag == key : p.flag == key; });
      if (found == parameters_.end() || found->index >= 0)
      {
        return fail("unknown option '" + argument + "'");
      }
      if (found->tag == "boolean")
      {
        values_[found->name] = {"true"};
        continue;
      }
      if (i + 1 >= argc)
      {
        return fail("option '" + argument + "' needs a value");
      }
      const std::string value = argv[++i];
      const std::string problem = checkValue(*found, value);
      if (!problem.empty())
      {
        return fail("option '" + argument + "' " + problem + ", got '" + value + "'");
      }
      auto& slot = values_[found->name];
      if (!found->multiple)
      {
        slot.clear();
      }
      slot.push_back(value);
      continue;
    }
    positional.push_back(argument);
  }
  const std::vector<const CliParameter*> indexed = indexedParameters();
  if (positional.size() > indexed.size())
  {
    return fail("too many arguments ('" + positional[indexed.size()] + "')");
  }
  for (size_t k = 0; k < indexed.size(); ++k)
  {
    if (k >= positional.size())
    {
      return fail("missing argument <" + indexed[k]->name + ">");
    }
    const std::string problem = checkValue(*indexed[k], positional[k]);
    if (!problem.empty())
    {
      return fail("argument <" + indexed[k]->name + "> " + problem);
    }
    values_[indexed[k]->name] = {positional[k]};
  }
  if (echo)
  {
    for (const auto& p : parameters_)
    {
      if (!p.isReturnParameter())
      {
        out << p.name << ": " << (has(p.name) ? text(p.name) : std::string("(not set)")) << "\n";
      }
    }
  }
  exitCode = 0;
  return true;
}

bool CliModule::has(const std::string& name) const
{
  return values_.count(name) || !parameter(name).defaultValue.empty();
}

std::string CliModule::text(const std::string& name) const
{
  const auto found = values_.find(name);
  if (found != values_.end() && !found->second.empty())
  {
    return found->second.back();
  }
  return parameter(name).defaultValue;
}

bool CliModule::boolean(const std::string& name) const
{
  return text(name) == "true";
}

double CliModule::number(const std::string& name) const
{
  double value = 0.0;
  parseNumber(text(name), value);
  return value;
}

int CliModule::integer(const std::string& name) const
{
  long value = 0;
  parseInteger(text(name), value);
  return static_cast<int>(value);
}

std::vector<double> CliModule::numbers(const std::string& name) const
{
  std::vector<double> result;
  if (!has(name))
  {
    return result;
  }
  for (const auto& part : split(text(name), ','))
  {
    double value = 0.0;
    parseNumber(part, value);
    result.push_back(value);
  }
  return result;
}

std::vector<std::array<double, 3>> CliModule::points(const std::string& name) const
{
  std::vector<std::array<double, 3>> result;
  const auto found = values_.find(name);
  if (found == values_.end())
  {
    return result;
  }
  for (const auto& value : found->second)
  {
    const auto parts = split(value, ',');
    std::array<double, 3> point{};
    for (size_t k = 0; k < 3 && k < parts.size(); ++k)
    {
      parseNumber(parts[k], point[k]);
    }
    result.push_back(point);
  }
  return result;
}

std::string CliModule::usage(const std::string& program) const
{
  std::ostringstream out;
  out << title_ << (version_.empty() ? "" : " " + version_) << "\n";
  if (!description_.empty())
  {
    out << description_ << "\n";
  }
  out << "\nUsage: " << program << " [options]";
  const std::vector<const CliParameter*> indexed = indexedParameters();
  for (const auto* p : indexed)
  {
    out << " <" << p->name << ">";
  }
  out << "\n\n";
  for (const auto* p : indexed)
  {
    out << "  <" << p->name << ">  " << p->description << "\n";
  }
  for (const auto& p : parameters_)
  {
    if (p.index >= 0 || p.isReturnParameter())
    {
      continue;
    }
    std::string flags = p.flag.empty() ? "" : "-" + p.flag;
    if (!p.longflag.empty())
    {
      flags += (flags.empty() ? "" : ", ") + std::string("--") + p.longflag;
    }
    out << "  " << flags << (p.tag == "boolean" ? "" : " <" + p.tag + ">") << "  " << p.description;
    if (!p.elements.empty())
    {
      std::string choices;
      for (const auto& e : p.elements)
      {
        choices += (choices.empty() ? "" : "|") + e;
      }
      out << " (" << choices << ")";
    }
    if (!p.defaultValue.empty())
    {
      out << " [default: " << p.defaultValue << "]";
    }
    if (p.multiple)
    {
      out << " (may be repeated)";
    }
    out << "\n";
  }
  out << "  --xml  print the module's XML description\n"
      << "  --returnparameterfile <file>  write the results as name = value lines\n"
      << "  --echo  print the parameters before running\n";
  return out.str();
}

void CliModule::writeReturnParameters(
    const std::vector<std::pair<std::string, std::string>>& values, const std::string& path)
{
  std::string text;
  for (const auto& [name, value] : values)
  {
    text += name + " = " + value + "\n";
  }
  writeBytes(path, {text});
}

SlicerProgress::SlicerProgress(std::ostream& out, std::string filterName,
                               const std::string& comment)
    : out_(out), name_(std::move(filterName)), startTime_(secondsNow())
{
  out_ << "<filter-start>\n<filter-name>" << name_ << "</filter-name>\n<filter-comment> \""
       << comment << "\" </filter-comment>\n</filter-start>" << std::endl;
}

SlicerProgress::~SlicerProgress()
{
  finish();
}

void SlicerProgress::report(double fraction, const std::string& comment)
{
  if (finished_)
  {
    return;
  }
  fraction = std::clamp(fraction, last_, 1.0);
  if (!comment.empty() && comment != lastComment_)
  {
    out_ << "<filter-comment> \"" << comment << "\" </filter-comment>\n";
    lastComment_ = comment;
  }
  last_ = fraction;
  out_ << "<filter-progress>" << std::fixed << std::setprecision(4) << fraction
       << "</filter-progress>" << std::defaultfloat << std::endl;
}

void SlicerProgress::finish()
{
  if (finished_)
  {
    return;
  }
  finished_ = true;
  out_ << "<filter-end>\n<filter-name>" << name_ << "</filter-name>\n<filter-time>" << std::fixed
       << std::setprecision(2) << secondsNow() - startTime_ << "</filter-time>\n</filter-end>"
       << std::defaultfloat << std::endl;
}

} // namespace tubular::cli
