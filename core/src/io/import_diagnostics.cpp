#include "auf/core/io/import_diagnostics.hpp"

#include <sstream>

namespace auf {

void ImportDiagnostics::Skip(const InputError& error) {
  ++rows_skipped;
  if (skipped_messages.size() < kKeptMessages) skipped_messages.emplace_back(error.what());
}

void ImportDiagnostics::Exclude(const std::string& reason, std::size_t count) {
  excluded[reason] += count;
}

void ImportDiagnostics::Merge(const ImportDiagnostics& other) {
  rows_read += other.rows_read;
  rows_skipped += other.rows_skipped;
  for (const std::string& message : other.skipped_messages) {
    if (skipped_messages.size() < kKeptMessages) skipped_messages.push_back(message);
  }
  for (const auto& [reason, count] : other.excluded) excluded[reason] += count;
}

std::string ImportDiagnostics::Summary() const {
  std::ostringstream out;
  out << rows_read << " rows read, " << rows_skipped << " malformed rows skipped\n";
  for (const std::string& message : skipped_messages) out << "  skipped: " << message << '\n';
  if (rows_skipped > skipped_messages.size()) {
    out << "  ... and " << rows_skipped - skipped_messages.size() << " more\n";
  }
  for (const auto& [reason, count] : excluded) out << "  excluded " << reason << ": " << count << '\n';
  return out.str();
}

}  // namespace auf
