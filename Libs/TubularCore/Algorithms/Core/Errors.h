#pragma once

#include <stdexcept>
#include <string>

namespace tubular
{

/// Base of every error the algorithms throw. The message is written for the user: it says
/// what is wrong and, where possible, what to do about it.
class Error : public std::runtime_error
{
public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

/// The input is malformed: empty, non-finite coordinates, indices out of range, a bad option.
class InvalidInputError : public Error
{
public:
  using Error::Error;
};

/// The input is well-formed but has the wrong topology for the operation (for example a
/// surface with three boundaries where a tube is needed).
class TopologyError : public Error
{
public:
  using Error::Error;
};

/// A numerical step failed (a factorization, an iteration that did not converge).
class SolverError : public Error
{
public:
  using Error::Error;
};

/// The caller asked to stop (a keepGoing callback returned false).
class CancelledError : public Error
{
public:
  using Error::Error;
};

} // namespace tubular
