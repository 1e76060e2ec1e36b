#include "io/text_table.hpp"

#include <cctype>
#include <cmath>
#include <fstream>
#include <sstream>
#include <system_error>

#include "auf/core/types/scan.hpp"

namespace auf::io_detail {

std::string ReadFileText(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    throw IoError(path.string() + ": file not found");
  }
  if (std::filesystem::is_directory(path, ec)) {
    throw IoError(path.string() + ": is a directory, expected a file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path.string() + ": cannot open for reading");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw IoError(path.string() + ": read error");
  return buffer.str();
}

std::string AsciiLower(std::string_view text) {
  std::string lower(text);
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return lower;
}

std::vector<std::string> SplitCsvLine(std::string_view line, const std::string& file,
                                      std::size_t line_number, char separator) {
  std::vector<std::string> fields;
  std::string field;
  bool quoted = false, was_quoted = false;
  auto finish = [&]() {
    if (!was_quoted) {
      const auto begin = field.find_first_not_of(" \t");
      const auto end = field.find_last_not_of(" \t");
      field = begin == std::string::npos ? std::string() : field.substr(begin, end - begin + 1);
    }
    fields.push_back(std::move(field));
    field.clear();
    was_quoted = false;
  };
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"') {
        if (i + 1 < line.size() && line[i + 1] == '"') {
          field += '"';
          ++i;
        } else {
          quoted = false;
        }
      } else {
        field += c;
      }
    } else if (c == '"' && field.find_first_not_of(" \t") == std::string::npos) {
      field.clear();
      quoted = true;
      was_quoted = true;
    } else if (c == separator) {
      finish();
    } else {
      field += c;
    }
  }
  if (quoted) throw InputError(file, line_number, "", "unterminated quoted field");
  finish();
  return fields;
}

std::vector<std::string> SplitCsvRow(std::string_view line, const FieldContext& at, std::size_t columns,
                                     std::string_view kind) {
  std::vector<std::string> fields = SplitCsvLine(line, at.file, at.line);
  if (fields.size() != columns) {
    throw InputError(at.file, at.line, "",
                     "has " + std::to_string(fields.size()) + " columns, " + std::string(kind) + " " +
                         std::to_string(columns));
  }
  return fields;
}

LineCursor::LineCursor(std::string text, std::string label)
    : text_(std::move(text)), label_(std::move(label)) {
  if (text_.size() >= 3 && text_.compare(0, 3, "\xEF\xBB\xBF") == 0) position_ = 3;
}

bool LineCursor::Next(std::string_view* line) {
  if (position_ >= text_.size()) return false;
  std::size_t end = text_.find('\n', position_);
  if (end == std::string::npos) end = text_.size();
  std::string_view view(text_.data() + position_, end - position_);
  if (!view.empty() && view.back() == '\r') view.remove_suffix(1);
  position_ = end + 1;
  ++line_number_;
  *line = view;
  return true;
}

bool LineCursor::NextContent(std::string_view* line) {
  while (Next(line)) {
    const auto first = line->find_first_not_of(" \t");
    if (first != std::string_view::npos && (*line)[first] != '#') return true;
  }
  return false;
}

namespace {
[[noreturn]] void Fail(const FieldContext& at, std::string_view field, std::string_view text,
                       const std::string& rule) {
  throw InputError(at.file, at.line, std::string(field), "= '" + std::string(text) + "': " + rule);
}
}  // namespace

double ParseFiniteDouble(const FieldContext& at, std::string_view field, std::string_view text) {
  if (text.empty()) Fail(at, field, text, "must be a number, is empty");
  std::string_view digits = text;
  if (digits.front() == '+') digits.remove_prefix(1);
  double value = 0.0;
  const auto result = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (result.ec == std::errc::result_out_of_range) Fail(at, field, text, "number out of range");
  if (result.ec != std::errc() || result.ptr != digits.data() + digits.size()) {
    Fail(at, field, text, "must be a number");
  }
  if (!std::isfinite(value)) Fail(at, field, text, "must be finite");
  return value;
}

long long ParseInteger(const FieldContext& at, std::string_view field, std::string_view text) {
  if (text.empty()) Fail(at, field, text, "must be an integer, is empty");
  long long value = 0;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  if (result.ec != std::errc() || result.ptr != text.data() + text.size()) {
    Fail(at, field, text, "must be an integer");
  }
  return value;
}

double ParseRssiDbm(const FieldContext& at, std::string_view field, std::string_view text) {
  const double value = ParseFiniteDouble(at, field, text);
  if (value < kMinRssiDbm || value > kMaxRssiDbm) {
    Fail(at, field, text, "RSSI must be within [-127, 0] dBm");
  }
  return value;
}

std::string CsvField(std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(text);
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + "\"";
}

std::string FormatDouble(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

}  // namespace auf::io_detail
