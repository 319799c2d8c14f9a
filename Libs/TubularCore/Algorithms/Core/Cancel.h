#pragma once

#include <atomic>

namespace tubular
{

/// Clears a logic's cancel request when its run ends, however it ends: a request made from
/// another thread before the run got going is honoured, and none outlives its run.
class ClearOnExit
{
public:
  explicit ClearOnExit(std::atomic<bool>& flag) : flag_(flag) {}
  ~ClearOnExit() { flag_ = false; }
  ClearOnExit(const ClearOnExit&) = delete;
  ClearOnExit& operator=(const ClearOnExit&) = delete;

private:
  std::atomic<bool>& flag_;
};

} // namespace tubular
