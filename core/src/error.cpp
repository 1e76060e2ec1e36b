#include "auf/core/error.hpp"

#include <utility>

namespace auf {

namespace {
std::string FormatInputError(const std::string& file, std::size_t line, const std::string& field,
                             const std::string& message) {
  std::string text;
  text.append(file.empty() ? "<input>" : file);
  if (line > 0) text.append(":").append(std::to_string(line));
  text.append(": ");
  if (!field.empty()) text.append("field '").append(field).append("' ");
  text.append(message);
  return text;
}
}  // namespace

InputError::InputError(std::string file, std::size_t line, std::string field,
                       const std::string& message)
    : Error(FormatInputError(file, line, field, message)),
      file_(std::move(file)),
      line_(line),
      field_(std::move(field)) {}

namespace detail {
CheckFailure::CheckFailure(const char* file, int line, const char* condition) {
  stream_ << file << ":" << line << ": check failed: " << condition << ": ";
}
CheckFailure::~CheckFailure() noexcept(false) { throw InternalError(stream_.str()); }
}  // namespace detail

}  // namespace auf
