// compute/core/utf8_text.h: text from input files made valid UTF-8 where it is read, so that
// every later stage (JSON output, Pango markup, PDF text) can take it as it is. A CDM's
// OBJECT_NAME in Latin-1 made `apsis pc --json` exit 1 (nlohmann's type_error.316, issue 15
// item 6).
#pragma once
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace apsis::compute {

// The byte offset of the first byte of `text` that does not start a valid UTF-8 sequence
// (illegal, overlong, a surrogate, beyond U+10FFFF, or cut short); nullopt when all is valid.
std::optional<std::size_t> first_invalid_utf8(std::string_view text);

// `text` with each invalid sequence replaced by U+FFFD (the replacement character, as
// g_utf8_make_valid and nlohmann's error_handler_t::replace do).
std::string make_valid_utf8(std::string_view text);

}  // namespace apsis::compute
