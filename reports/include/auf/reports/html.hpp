#pragma once
/// \file
/// Building blocks of self-contained HTML reports: escaping of every string that comes from
/// data, and base64 for embedding images as data: URIs (no external request of any kind).

#include <string>
#include <string_view>

namespace auf::reports {

/// Escapes &, <, >, " and ' for use in HTML text and attribute values.
std::string HtmlEscape(std::string_view text);
/// Standard base64 (RFC 4648) with padding.
std::string Base64Encode(std::string_view bytes);
/// `data:<mime>;base64,<...>` URI.
std::string DataUri(std::string_view mime, std::string_view bytes);

}  // namespace auf::reports
