#pragma once
// Private helper of core/src/io: line-oriented CSV reading with positions for error messages.
// Every loader reads through it so that every bad-input message has the same form:
//   file:line: field 'name' = value: rule

#include <charconv>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "auf/core/error.hpp"

namespace auf::io_detail {

/// Reads a whole file; IoError naming the path if it is missing or unreadable.
std::string ReadFileText(const std::filesystem::path& path);

/// Splits one CSV line into fields: comma separated, RFC 4180 double quotes, surrounding spaces
/// of unquoted fields trimmed. Throws InputError on an unterminated quote.
std::vector<std::string> SplitCsvLine(std::string_view line, const std::string& file,
                                      std::size_t line_number, char separator = ',');

/// Iterates the lines of a text with 1-based numbers; strips a UTF-8 BOM and trailing '\r'.
class LineCursor {
 public:
  LineCursor(std::string text, std::string label);
  /// Next line, or false at the end.
  bool Next(std::string_view* line);
  /// Next line that is neither blank nor a '#' comment, or false at the end.
  bool NextContent(std::string_view* line);
  std::size_t line_number() const { return line_number_; }
  const std::string& label() const { return label_; }

 private:
  std::string text_;
  std::string label_;
  std::size_t position_ = 0;
  std::size_t line_number_ = 0;
};

/// Positioned field parsing: each throws InputError(file, line, field, "= 'text': rule").
struct FieldContext {
  const std::string& file;
  std::size_t line;
};
/// One CSV row split and checked to have `columns` fields: InputError "has N columns, KIND M"
/// otherwise (KIND: "the header has" for a header's width, "expected" for a format's).
std::vector<std::string> SplitCsvRow(std::string_view line, const FieldContext& at, std::size_t columns,
                                     std::string_view kind = "the header has");
double ParseFiniteDouble(const FieldContext& at, std::string_view field, std::string_view text);
long long ParseInteger(const FieldContext& at, std::string_view field, std::string_view text);
/// An RSSI in dBm within [kMinRssiDbm, kMaxRssiDbm].
double ParseRssiDbm(const FieldContext& at, std::string_view field, std::string_view text);

/// ASCII lower case (header names, SSIDs).
std::string AsciiLower(std::string_view text);

/// Quotes a CSV field if it contains a separator, a quote or a line break.
std::string CsvField(std::string_view text);
/// Shortest text that reads back to the same double ("%.17g" trimmed via to_chars).
std::string FormatDouble(double value);

}  // namespace auf::io_detail
