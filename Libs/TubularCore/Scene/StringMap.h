#pragma once

#include <map>
#include <string>
#include <vector>

namespace tubular::detail
{

/// The named string values nodes keep (attributes, references, parameters). Setting nullptr
/// removes an entry. set() returns whether anything changed, so callers fire Modified once.
class StringMap
{
public:
  bool set(const char* key, const char* value)
  {
    if (!key)
    {
      return false;
    }
    if (!value)
    {
      return entries_.erase(key) > 0;
    }
    auto found = entries_.find(key);
    if (found != entries_.end() && found->second == value)
    {
      return false;
    }
    entries_[key] = value;
    return true;
  }

  /// nullptr when absent.
  const char* get(const char* key) const
  {
    const auto found = key ? entries_.find(key) : entries_.end();
    return found == entries_.end() ? nullptr : found->second.c_str();
  }

  std::vector<std::string> keys() const
  {
    std::vector<std::string> names;
    for (const auto& entry : entries_)
    {
      names.push_back(entry.first);
    }
    return names;
  }

  const std::map<std::string, std::string>& entries() const { return entries_; }

private:
  std::map<std::string, std::string> entries_;
};

} // namespace tubular::detail
