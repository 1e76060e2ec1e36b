#pragma once
/// \file
/// Typed errors for auf. Bad input and I/O throw a subclass of auf::Error; broken invariants
/// throw auf::InternalError through AUF_CHECK. Numeric outcomes (fits, filters) are Summaries,
/// never exceptions.

#include <cstddef>
#include <sstream>
#include <stdexcept>
#include <string>

namespace auf {

/// Base of every error auf throws on purpose.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Bad content in an input file or stream. what() reads `file:line: field 'name' = value: rule`.
class InputError : public Error {
 public:
  /// \param file  file name as the user gave it (or a stream label such as "<stdin>").
  /// \param line  1-based line number; 0 when the error concerns the whole file.
  /// \param field column, key or element name; empty when not applicable.
  /// \param message the value and the violated rule, e.g. "= nan: must be finite".
  InputError(std::string file, std::size_t line, std::string field, const std::string& message);

  const std::string& file() const { return file_; }
  std::size_t line() const { return line_; }
  const std::string& field() const { return field_; }

 private:
  std::string file_;
  std::size_t line_;
  std::string field_;
};

/// Invalid parameters (a Params struct, a scenario or a command-line option).
class ConfigError : public Error {
 public:
  using Error::Error;
};

/// A file or folder could not be read, written or renamed.
class IoError : public Error {
 public:
  using Error::Error;
};

/// A planning stage could not produce a result for valid input.
class PlanningError : public Error {
 public:
  using Error::Error;
};
class RegionUnreachable : public PlanningError {
 public:
  using PlanningError::PlanningError;
};
class EmptyCoverage : public PlanningError {
 public:
  using PlanningError::PlanningError;
};

/// A broken invariant: a bug in auf, not in the input.
class InternalError : public Error {
 public:
  using Error::Error;
};

namespace detail {
/// Collects the streamed message of a failed AUF_CHECK and throws InternalError on destruction.
class CheckFailure {
 public:
  CheckFailure(const char* file, int line, const char* condition);
  CheckFailure(const CheckFailure&) = delete;
  CheckFailure& operator=(const CheckFailure&) = delete;
  [[noreturn]] ~CheckFailure() noexcept(false);
  template <typename T>
  CheckFailure& operator<<(const T& value) {
    stream_ << value;
    return *this;
  }

 private:
  std::ostringstream stream_;
};
}  // namespace detail

}  // namespace auf

/// Checks an invariant in every build type; on failure throws auf::InternalError naming
/// file:line, the condition and the streamed explanation: `AUF_CHECK(n > 0) << "n = " << n;`
#define AUF_CHECK(condition) \
  if (condition) {           \
  } else                     \
    ::auf::detail::CheckFailure(__FILE__, __LINE__, #condition)
