#include "compute/core/utf8_text.h"

// Boost.Locale's UTF-8 decoder (header-only part) rather than a hand-written one: it rejects
// overlong forms, surrogates and code points beyond U+10FFFF, as RFC 3629 requires.
#include <boost/locale/utf.hpp>

namespace apsis::compute {
namespace {
using utf8 = boost::locale::utf::utf_traits<char>;

bool is_error(boost::locale::utf::code_point c) {
  return c == boost::locale::utf::illegal || c == boost::locale::utf::incomplete;
}
}  // namespace

std::optional<std::size_t> first_invalid_utf8(std::string_view text) {
  const char* p = text.data();
  const char* const end = text.data() + text.size();
  while (p != end) {
    const char* start = p;
    if (is_error(utf8::decode(p, end))) return static_cast<std::size_t>(start - text.data());
  }
  return std::nullopt;
}

std::string make_valid_utf8(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  const char* p = text.data();
  const char* const end = text.data() + text.size();
  while (p != end) {
    const char* start = p;
    if (is_error(utf8::decode(p, end))) {
      out += "\xEF\xBF\xBD";  // U+FFFD
      p = start + 1;          // resynchronise on the next byte
    } else {
      out.append(start, p);
    }
  }
  return out;
}

}  // namespace apsis::compute
