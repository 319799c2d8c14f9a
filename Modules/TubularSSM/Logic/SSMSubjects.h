#pragma once

// The subjects of a TubularSSM run: the files of the input folder (one subject per surface,
// image or DICOM series folder) and the optional subject table (subjects.csv).

#include <Eigen/Core>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace tubular::ssm
{

struct SubjectRecord
{
  std::string id;   // file name without its extension(s)
  std::string path; // the file, or the DICOM series folder
  bool image = false;
  char side = 'R'; // 'L': mirrored across the sagittal plane before modelling
  std::string group;
  std::string pair;
  std::string age;
  /// Where the tube ends or the bone is to be opened, RAS mm (the table gives LPS).
  std::optional<Eigen::Vector3d> firstEnd, secondEnd;
};

struct SubjectList
{
  std::vector<SubjectRecord> subjects; // sorted by id
  std::string tablePath;               // the table used ("" when none)
  /// Files of the folder that are not subjects (unknown extensions), and table rows whose
  /// subject has no file.
  std::vector<std::string> ignored;
  std::vector<std::string> missing;
  /// Files of the folder that would be subjects but are not in the table: left out.
  std::vector<std::string> notInTable;
  /// Entries that are neither regular files nor folders (FIFOs, devices, dangling links): left
  /// out unread.
  std::vector<std::string> unreadable;
};

/// A row of a subject table: its cells by lower-case column name, and its line number.
struct TableRow
{
  std::map<std::string, std::string> cells;
  int line = 0;
};

/// The rows of a subject table by id (CSV, or TSV by extension or by its header; a UTF-8 byte
/// order mark, blank lines and # comments allowed; ids are text, "001" stays "001"). Throws
/// InvalidInputError naming the table and the line: no column id, a row without an id, an id
/// given twice, more cells than columns, or a path that is no regular file.
std::map<std::string, TableRow> readSubjectTable(const std::string& path);

/// One subject from a file (or a DICOM series folder) outside any subject folder, with its side.
/// Throws InvalidInputError for a missing path or an extension that is no subject.
SubjectRecord subjectFromPath(const std::string& path, char side = 'R');

/// The subjects of `folder`: .nrrd .nhdr .nii .nii.gz .mha .mhd images, .vtk .vtp .stl .ply .obj
/// surfaces, sub-folders (DICOM series). `table` (CSV or TSV; "" = `folder`/subjects.csv when it
/// exists) adds sides, groups, pairs, ages and end points. `skipFolder` (the output folder, when
/// inside the input folder) is not a subject. Throws InvalidInputError naming the folder or the
/// table, the row and the column for anything it cannot read (an unknown side, a bad point, two
/// rows for one id).
SubjectList discoverSubjects(const std::string& folder, const std::string& table = "",
                             const std::string& skipFolder = "");

} // namespace tubular::ssm
