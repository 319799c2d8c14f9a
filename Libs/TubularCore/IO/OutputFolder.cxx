#include "IO/OutputFolder.h"

#include "Core/Errors.h"
#include "IO/AtomicFile.h"
#include "IO/Digest.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/file.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace tubular
{

namespace
{

// Whether the process `pid` still runs (or runs under another user).
bool processRuns(long pid)
{
  if (pid <= 0)
  {
    return false;
  }
  return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

// The pid in "<prefix><pid>" or "<prefix><pid>-...", or -1.
long pidAfter(const std::string& name, const std::string& prefix)
{
  if (name.compare(0, prefix.size(), prefix) != 0 || name.size() == prefix.size())
  {
    return -1;
  }
  size_t end = prefix.size();
  while (end < name.size() && std::isdigit(static_cast<unsigned char>(name[end])))
  {
    ++end;
  }
  if (end == prefix.size() || (end < name.size() && name[end] != '-'))
  {
    return -1;
  }
  return std::stol(name.substr(prefix.size(), end - prefix.size()));
}

std::string relativeName(const fs::path& path, const fs::path& root)
{
  return path.lexically_relative(root).generic_string();
}

bool underFolder(const std::string& relative, const std::vector<std::string>& folders)
{
  return std::any_of(folders.begin(), folders.end(),
                     [&](const std::string& f)
                     { return relative == f || relative.compare(0, f.size() + 1, f + "/") == 0; });
}

// Every entry of `root` that is not a directory, as relative paths.
std::vector<std::string> filesIn(const fs::path& root)
{
  std::vector<std::string> files;
  std::error_code error;
  for (auto it = fs::recursive_directory_iterator(root, error);
       !error && it != fs::recursive_directory_iterator(); it.increment(error))
  {
    if (!it->is_directory(error) || it->is_symlink(error))
    {
      files.push_back(relativeName(it->path(), root));
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

void renameOrThrow(const fs::path& from, const fs::path& to)
{
  std::error_code error;
  fs::rename(from, to, error);
  if (error)
  {
    throw InvalidInputError("'" + from.string() + "' could not be renamed to '" + to.string() +
                            "' (" + error.message() + ")");
  }
}

} // namespace

std::optional<FolderManifest> readFolderManifest(const std::string& folder,
                                                 const std::string& marker)
{
  const fs::path path = fs::path(folder) / marker;
  std::error_code error;
  if (!fs::exists(path, error))
  {
    return std::nullopt;
  }
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  const nlohmann::json j = nlohmann::json::parse(text.str(), nullptr, false);
  if (!in || !j.is_object() || !j.contains("writtenBy") || !j["writtenBy"].is_string())
  {
    throw InvalidInputError("'" + path.string() +
                            "' is damaged: it is not the marker of an "
                            "output folder");
  }
  FolderManifest m;
  m.module = j["writtenBy"].get<std::string>();
  m.format = j.value("format", 1);
  m.complete = j.value("complete", false);
  if (j.contains("files") && j["files"].is_object())
  {
    for (const auto& [name, digest] : j["files"].items())
    {
      if (digest.is_string())
      {
        m.files[name] = digest.get<std::string>();
      }
    }
  }
  if (j.contains("folders") && j["folders"].is_array())
  {
    for (const auto& f : j["folders"])
    {
      if (f.is_string())
      {
        m.folders.push_back(f.get<std::string>());
      }
    }
  }
  return m;
}

FolderManifest describeFolder(const std::string& folder, const std::string& marker,
                              const std::string& module, const std::vector<std::string>& folders)
{
  FolderManifest manifest;
  manifest.module = module;
  manifest.complete = true;
  manifest.folders = folders;
  for (const std::string& f : filesIn(folder))
  {
    if (f != marker && !underFolder(f, folders))
    {
      manifest.files[f] = contentDigest((fs::path(folder) / f).string());
    }
  }
  return manifest;
}

void writeFolderManifest(const std::string& folder, const std::string& marker,
                         const FolderManifest& manifest)
{
  nlohmann::json j = {{"writtenBy", manifest.module},
                      {"format", 2},
                      {"complete", manifest.complete},
                      {"files", manifest.files},
                      {"folders", manifest.folders}};
  writeFileAtomically((fs::path(folder) / marker).string(), {j.dump(1) + "\n"});
}

void requireListedFiles(const std::string& folder, const FolderManifest& manifest)
{
  for (const auto& entry : manifest.files)
  {
    std::error_code error;
    if (!fs::is_regular_file(fs::path(folder) / entry.first, error))
    {
      throw InvalidInputError("'" + folder + "' is incomplete: " + entry.first +
                              " is missing; write the folder again");
    }
  }
}

void verifyFolder(const std::string& folder, const FolderManifest& manifest,
                  const std::vector<std::string>& only)
{
  const auto check = [&](const std::string& name, const std::string& digest)
  {
    const fs::path path = fs::path(folder) / name;
    std::error_code error;
    if (!fs::is_regular_file(path, error))
    {
      throw InvalidInputError("'" + folder + "' is incomplete: " + name +
                              " is missing; write the folder again");
    }
    if (contentDigest(path.string()) != digest)
    {
      throw InvalidInputError("'" + path.string() + "' is damaged (its content is not what " +
                              manifest.module + " wrote); write the folder again");
    }
  };
  if (only.empty())
  {
    for (const auto& [name, digest] : manifest.files)
    {
      check(name, digest);
    }
    return;
  }
  for (const std::string& name : only)
  {
    const auto it = manifest.files.find(name);
    if (it == manifest.files.end())
    {
      throw InvalidInputError("'" + folder + "' does not list " + name +
                              " among the files it holds; write the folder again");
    }
    check(it->first, it->second);
  }
}

bool isInsideFolder(const std::string& path, const std::string& folder)
{
  std::error_code error;
  const fs::path p = fs::weakly_canonical(fs::absolute(path, error), error);
  const fs::path f = fs::weakly_canonical(fs::absolute(folder, error), error);
  if (error)
  {
    return false;
  }
  auto pi = p.begin(), fi = f.begin();
  for (; fi != f.end(); ++fi, ++pi)
  {
    if (fi->empty())
    {
      continue; // a trailing separator
    }
    if (pi == p.end() || *pi != *fi)
    {
      return false;
    }
  }
  return true;
}

void removeDeadRunsDebris(const std::string& folder)
{
  std::error_code error;
  const fs::path out = fs::absolute(fs::path(folder).lexically_normal(), error);
  const fs::path parent = out.parent_path();
  const std::string name = out.filename().string();
  if (name.empty() || !fs::is_directory(parent, error))
  {
    return;
  }
  for (const auto& entry : fs::directory_iterator(parent, error))
  {
    const std::string n = entry.path().filename().string();
    const long partial = pidAfter(n, name + ".partial-");
    const long old = pidAfter(n, name + ".old-");
    if (partial > 0 && !processRuns(partial))
    {
      fs::remove_all(entry.path(), error);
    }
    else if (old > 0 && !processRuns(old))
    {
      if (!fs::exists(out, error))
      {
        fs::rename(entry.path(), out, error); // the previous output, moved aside, comes back
      }
      else
      {
        fs::remove_all(entry.path(), error);
      }
    }
  }
  if (!fs::is_directory(out, error))
  {
    return;
  }
  std::vector<fs::path> dead;
  for (auto it = fs::recursive_directory_iterator(out, error);
       !error && it != fs::recursive_directory_iterator(); it.increment(error))
  {
    const long pid = pidAfter(it->path().filename().string(), ".partial-");
    if (pid > 0 && !processRuns(pid))
    {
      dead.push_back(it->path());
    }
  }
  for (const fs::path& p : dead)
  {
    fs::remove_all(p, error);
  }
}

void checkOutputFolder(const std::string& folder, const std::string& marker,
                       const std::string& module, const std::vector<std::string>& inputs)
{
  removeDeadRunsDebris(folder);
  std::error_code error;
  const fs::path path(folder);
  for (const std::string& input : inputs)
  {
    if (!input.empty() && isInsideFolder(input, folder))
    {
      throw InvalidInputError(
          "output folder '" + folder + "' " +
          (isInsideFolder(folder, input) ? std::string("is") : std::string("holds")) +
          " the input '" + input +
          "'; writing it would replace the input: choose another folder "
          "(nothing was changed)");
    }
  }
  if (!fs::exists(path, error))
  {
    if (!fs::is_directory(fs::absolute(path, error).parent_path(), error))
    {
      throw InvalidInputError("output folder '" + folder + "': the folder '" +
                              fs::absolute(path, error).parent_path().string() +
                              "' does not exist");
    }
    return;
  }
  if (!fs::is_directory(path, error))
  {
    throw InvalidInputError("output folder '" + folder + "' is a file; give a folder");
  }
  if (fs::is_empty(path, error))
  {
    return;
  }
  const std::optional<FolderManifest> manifest = readFolderManifest(folder, marker);
  const std::string refusal =
      "output folder '" + folder + "' holds files that " + module + " did not write";
  const std::string advice = "; choose an empty or new folder (nothing was changed in it)";
  if (!manifest || manifest->module != module)
  {
    throw InvalidInputError(refusal + advice);
  }
  if (manifest->format < 2)
  {
    throw InvalidInputError("output folder '" + folder + "' was written by an earlier version of " +
                            module +
                            ", which did not list its files, so files of yours in it could not be "
                            "told apart from them; remove it or choose another folder (nothing "
                            "was changed in it)");
  }
  std::vector<std::string> foreign;
  for (const std::string& f : filesIn(path))
  {
    if (f != marker && !manifest->files.count(f) && !underFolder(f, manifest->folders))
    {
      foreign.push_back(f);
    }
  }
  if (!foreign.empty())
  {
    std::string named;
    for (size_t k = 0; k < std::min<size_t>(3, foreign.size()); ++k)
    {
      named += (k ? ", " : "") + foreign[k];
    }
    throw InvalidInputError(refusal + " (" + named + (foreign.size() > 3 ? ", ..." : "") + ")" +
                            advice);
  }
}

FolderLock::FolderLock(const std::string& folder, const std::string& module)
{
  std::error_code error;
  const fs::path out = fs::absolute(fs::path(folder).lexically_normal(), error);
  path_ = (out.parent_path() / ("." + out.filename().string() + ".lock")).string();
  descriptor_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (descriptor_ < 0)
  {
    // A folder that cannot hold the lock cannot hold the output either: said when it is written.
    return;
  }
  if (::flock(descriptor_, LOCK_EX | LOCK_NB) != 0)
  {
    char holder[128] = {0};
    const ssize_t n = ::pread(descriptor_, holder, sizeof holder - 1, 0);
    ::close(descriptor_);
    descriptor_ = -1;
    throw InvalidInputError("output folder '" + folder + "' is being written by another run (" +
                            (n > 0 ? std::string(holder, static_cast<size_t>(n)) : "") +
                            "); wait for it to finish or choose another folder (nothing was "
                            "changed)");
  }
  const std::string text = module + ", process " + std::to_string(::getpid());
  if (::ftruncate(descriptor_, 0) == 0)
  {
    const ssize_t written = ::pwrite(descriptor_, text.data(), text.size(), 0);
    (void)written;
  }
}

FolderLock::~FolderLock()
{
  if (descriptor_ >= 0)
  {
    ::unlink(path_.c_str());
    ::close(descriptor_);
  }
}

StagedFolder::StagedFolder(const std::string& folder, const std::string& marker,
                           const std::string& module)
    : folder_(fs::absolute(folder).lexically_normal().string()), marker_(marker), module_(module)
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

void StagedFolder::adopt(const std::string& from, const std::string& name)
{
  adopted_.emplace_back(from, name);
}

void StagedFolder::commit()
{
  std::error_code error;
  std::vector<std::string> folders;
  for (const auto& [from, name] : adopted_)
  {
    folders.push_back(name);
    if (fs::exists(from, error))
    {
      renameOrThrow(from, fs::path(staging_) / name);
    }
  }
  writeFolderManifest(staging_, marker_, describeFolder(staging_, marker_, module_, folders));
  const fs::path out(folder_);
  const fs::path old =
      out.parent_path() / (out.filename().string() + ".old-" + std::to_string(::getpid()));
  if (fs::exists(out, error))
  {
    renameOrThrow(out, old);
  }
  renameOrThrow(staging_, out);
  committed_ = true;
  fs::remove_all(old, error);
}

} // namespace tubular
