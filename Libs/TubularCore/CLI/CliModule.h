#pragma once

#include <array>
#include <iosfwd>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace tubular::cli
{

/// One parameter of a Slicer CLI module's XML description.
struct CliParameter
{
  std::string tag; // integer, double, boolean, string, string-enumeration, point, geometry, ...
  std::string name;
  std::string flag;     // one letter, without "-"
  std::string longflag; // without "--"
  std::string label;
  std::string description;
  std::string defaultValue;
  std::string channel; // "input", "output" or empty
  std::string type;    // the tag's type attribute (e.g. "model" for geometry)
  std::string coordinateSystem;
  int index = -1; // positional index, -1 for flagged parameters
  bool multiple = false;
  std::vector<std::string> elements;       // choices of an enumeration
  std::vector<std::string> fileExtensions; // the tag's fileExtensions attribute (".png", ...)
  std::string group;     // the <label> of its <parameters> group
  bool advanced = false; // the group's advanced="true"
  std::optional<double> minimum, maximum;  // <constraints> of a number (each value of a vector)

  /// Whether the value names a file or folder (geometry, image, file, directory, pointfile,
  /// table, transform).
  bool isPath() const;

  /// Output parameters without flag or index are returned through --returnparameterfile.
  bool isReturnParameter() const
  {
    return channel == "output" && flag.empty() && longflag.empty() && index < 0;
  }
};

/// A Slicer CLI module driven by its XML description: the XML is the single source of the
/// parameters, their flags, types and defaults; parse() accepts exactly what it describes plus
/// the flags Slicer adds (--xml, --echo, --returnparameterfile, --processinformationaddress)
/// and --help.
class CliModule
{
public:
  /// Throws std::logic_error when the XML is not a valid module description (a build error).
  explicit CliModule(std::string xml);

  /// Parses the command line. Returns true when the module should run. Returns false when it
  /// should exit with `exitCode`: 0 after --xml or --help, non-zero after a bad argument (the
  /// message and the usage are written to `err`).
  bool parse(int argc, const char* const* argv, std::ostream& out, std::ostream& err,
             int& exitCode);

  /// Whether a value was given on the command line or has a default.
  bool has(const std::string& name) const;
  std::string text(const std::string& name) const;
  bool boolean(const std::string& name) const;
  double number(const std::string& name) const;
  int integer(const std::string& name) const;
  /// Comma-separated numbers (vectors) of the parameter's value.
  std::vector<double> numbers(const std::string& name) const;
  /// Every value of a (multiple) point parameter, as given (in the XML's coordinateSystem).
  std::vector<std::array<double, 3>> points(const std::string& name) const;

  const std::vector<CliParameter>& parameters() const { return parameters_; }
  const CliParameter& parameter(const std::string& name) const;
  const std::string& xml() const { return xml_; }
  const std::string& title() const { return title_; }
  const std::string& version() const { return version_; }
  const std::string& description() const { return description_; }
  std::string usage(const std::string& program) const;

  /// The file given with --returnparameterfile ("" when none).
  const std::string& returnParameterFile() const { return returnParameterFile_; }
  /// Writes "name = value" lines to `path`. Throws InvalidInputError when it cannot be written.
  static void writeReturnParameters(const std::vector<std::pair<std::string, std::string>>& values,
                                    const std::string& path);

private:
  /// The positional parameters in index order.
  std::vector<const CliParameter*> indexedParameters() const;

  std::string xml_;
  std::string title_;
  std::string version_;
  std::string description_;
  std::vector<CliParameter> parameters_;
  std::map<std::string, std::vector<std::string>> values_;
  std::string returnParameterFile_;
};

/// Progress in Slicer's CLI protocol on a stream: <filter-start>, <filter-progress> values in
/// [0, 1] that never decrease, <filter-end>. Each line is flushed.
class SlicerProgress
{
public:
  SlicerProgress(std::ostream& out, std::string filterName, const std::string& comment);
  ~SlicerProgress();
  void report(double fraction, const std::string& comment = {});
  void finish();

private:
  std::ostream& out_;
  std::string name_;
  double last_ = 0.0;
  std::string lastComment_;
  bool finished_ = false;
  double startTime_ = 0.0;
};

} // namespace tubular::cli
