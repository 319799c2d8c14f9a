#include "IO/OutputFolder.h"

#include "Core/Errors.h"
#include "IO/AtomicFile.h"

#include <filesystem>
#include <unistd.h>

namespace fs = std::filesystem;

namespace tubular
{

void checkOutputFolder(const std::string& folder, const std::string& marker,
                       const std::string& module, const std::string& inputFolder)
{
  std::error_code error;
  const fs::path path(folder);
  if (fs::exists(path, error))
  {
    if (!fs::is_directory(path, error))
    {
      throw InvalidInputError("output folder '" + folder + "' is a file; give a folder");
    }
    if (!inputFolder.empty() && fs::equivalent(path, inputFolder, error))
    {
      throw InvalidInputError("output folder '" + folder +
                              "' is the input folder; choose another one");
    }
    if (!fs::is_empty(path, error) && !fs::exists(path / marker, error))
    {
      throw InvalidInputError("output folder '" + folder + "' holds files that " + module +
                              " did not write; choose an empty or new folder (nothing was "
                              "changed in it)");
    }
  }
  else if (!fs::is_directory(fs::absolute(path, error).parent_path(), error))
  {
    throw InvalidInputError("output folder '" + folder + "': the folder '" +
                            fs::absolute(path, error).parent_path().string() + "' does not exist");
  }
}

StagedFolder::StagedFolder(const std::string& folder, const std::string& marker,
                           const std::string& module)
    : folder_(fs::absolute(folder).string())
{
  const fs::path out(folder_);
  staging_ =
      (out.parent_path() / (out.filename().string() + ".partial-" + std::to_string(::getpid())))
          .string();
  std::error_code error;
  fs::remove_all(staging_, error);
  fs::create_directory(staging_, error);
  if (error)
  {
    throw InvalidInputError("cannot create '" + staging_ + "' (" + error.message() + ")");
  }
  writeFileAtomically(file(marker), {"{\"writtenBy\": \"" + module + "\", \"format\": 1}\n"});
}

StagedFolder::~StagedFolder()
{
  if (!committed_)
  {
    std::error_code error;
    fs::remove_all(staging_, error);
  }
}

std::string StagedFolder::file(const std::string& name) const
{
  return (fs::path(staging_) / name).string();
}

void StagedFolder::commit()
{
  const fs::path out(folder_);
  const fs::path old =
      out.parent_path() / (out.filename().string() + ".old-" + std::to_string(::getpid()));
  std::error_code error;
  if (fs::exists(out, error))
  {
    fs::rename(out, old);
  }
  fs::rename(staging_, out);
  committed_ = true;
  fs::remove_all(old, error);
}

} // namespace tubular
