// KVN lexer for CDMs (CCSDS 508.0-B-1 section 6), lenient where real files are: "KEY =value",
// "COMMENT =text" (CSpOC), trailing blanks, blank lines anywhere, CR/LF/CRLF/LFCR line ends,
// non-ASCII bytes inside values, mantissas longer than 16 digits.
#include <cctype>

#include "compute/ccsds/cdm_fields.h"
#include "compute/ccsds/cdm_reader.h"
#include "compute/core/input_error.h"

namespace apsis::compute::cdm_detail {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

bool is_key_char(char c) { return (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_'; }

}  // namespace

Fields lex_kvn(std::string_view text, const std::string& file) {
  Fields out;
  Section section = Section::header;
  int objects_seen = 0;
  bool first_key = true;
  int line_no = 0;
  size_t pos = 0;
  // A UTF-8 byte-order mark is harmless; skip it.
  if (text.substr(0, 3) == "\xEF\xBB\xBF") pos = 3;

  while (pos < text.size()) {
    // Find the end of this line: CR, LF, CRLF or LFCR.
    size_t end = pos;
    while (end < text.size() && text[end] != '\n' && text[end] != '\r') ++end;
    std::string_view raw = text.substr(pos, end - pos);
    size_t next = end;
    if (next < text.size()) {
      const char c = text[next++];
      if (next < text.size() && (text[next] == '\n' || text[next] == '\r') && text[next] != c)
        ++next;
    }
    pos = next;
    ++line_no;

    if (raw.size() > kMaxKvnLine) {
      throw InputError(file, line_no, "",
                       "line is " + std::to_string(raw.size()) +
                           " characters long; apsis reads lines of up to 65536 (the standard "
                           "allows 254)");
    }
    for (const char ch : raw) {
      const auto u = static_cast<unsigned char>(ch);
      if (u == 0) throw InputError(file, line_no, "", "binary data (NUL byte): not a KVN CDM");
      if (u < 0x20 && ch != '\t') {
        throw InputError(file, line_no, "",
                         "control character 0x" + std::string(1, "0123456789abcdef"[u >> 4]) +
                             std::string(1, "0123456789abcdef"[u & 15]) + ": not a KVN CDM");
      }
    }
    std::string_view line = trim(raw);
    if (line.empty()) continue;

    // COMMENT lines: "COMMENT text" and the CSpOC form "COMMENT = text".
    if (line.substr(0, 7) == "COMMENT" &&
        (line.size() == 7 || line[7] == ' ' || line[7] == '\t' || line[7] == '=')) {
      if (first_key) {
        throw InputError(file, line_no, "CCSDS_CDM_VERS",
                         "not a CDM: the first keyword must be CCSDS_CDM_VERS");
      }
      std::string_view body = line.substr(7);
      size_t k = 0;
      while (k < body.size() && (body[k] == ' ' || body[k] == '\t')) ++k;
      if (k < body.size() && body[k] == '=')
        body = trim(body.substr(k + 1));
      else
        body = body.substr(k < body.size() ? (k > 0 ? 1 : 0) : body.size());
      out.comments[static_cast<int>(section)].push_back({std::string(body), line_no});
      continue;
    }

    // KEY = value [unit]
    size_t k = 0;
    while (k < line.size() && is_key_char(line[k])) ++k;
    const std::string_view key = line.substr(0, k);
    size_t e = k;
    while (e < line.size() && (line[e] == ' ' || line[e] == '\t')) ++e;
    if (key.empty() || !(key[0] >= 'A' && key[0] <= 'Z') || e >= line.size() || line[e] != '=') {
      if (first_key) {
        throw InputError(file, line_no, "",
                         "not a CDM: expected 'CCSDS_CDM_VERS = ...' as the first line");
      }
      std::string shown(line.substr(0, 60));
      throw InputError(file, line_no, "",
                       "expected 'KEYWORD = value [unit]' (upper-case keyword), got '" + shown +
                           (line.size() > 60 ? "...'" : "'"));
    }
    if (first_key && key != "CCSDS_CDM_VERS") {
      throw InputError(file, line_no, std::string(key),
                       "not a CDM: the first keyword must be CCSDS_CDM_VERS");
    }
    first_key = false;
    std::string_view rest = trim(line.substr(e + 1));
    Field f;
    f.key = std::string(key);
    f.line = line_no;
    // Units: a trailing "[...]"; the standard puts at least one blank before it. CARA's
    // SingleCov samples end a value with a bare "[": an unclosed, empty bracket is read as no
    // unit (the standard one) with a warning; anything else after '[' is an error.
    const size_t bracket = rest.rfind('[');
    if (bracket != std::string_view::npos && rest.back() != ']') {
      if (!trim(rest.substr(bracket + 1)).empty()) {
        throw InputError(file, line_no, f.key, "unit has '[' without ']'");
      }
      out.warnings.push_back(InputError(file, line_no, f.key,
                                        "empty, unclosed unit bracket; the standard unit assumed")
                                 .what());
      rest = trim(rest.substr(0, bracket));
    } else if (!rest.empty() && rest.back() == ']') {
      const size_t open = rest.rfind('[');
      if (open == std::string_view::npos) {
        throw InputError(file, line_no, f.key, "unit has ']' without '['");
      }
      f.unit = std::string(trim(rest.substr(open + 1, rest.size() - open - 2)));
      rest = trim(rest.substr(0, open));
    }
    f.value = std::string(rest);

    if (f.key == "OBJECT") {
      ++objects_seen;
      if (objects_seen > 2) {
        throw InputError(file, line_no, "OBJECT", "a CDM has two objects; this is a third");
      }
      section = objects_seen == 1 ? Section::object1 : Section::object2;
      out.section_line[static_cast<int>(section)] = line_no;
      out.fields[static_cast<int>(section)].push_back(std::move(f));
      continue;
    }
    Section target = section;
    if (is_header_keyword(f.key)) {
      target = Section::header;
    } else if (is_relative_keyword(f.key)) {
      target = Section::relative;  // Orekit also accepts these inside object metadata
    } else if (section == Section::header) {
      target = Section::relative;  // the first non-header keyword opens the relative block
    }
    if (target == Section::relative && section == Section::header) {
      section = Section::relative;
      out.section_line[1] = line_no;
    }
    out.fields[static_cast<int>(target)].push_back(std::move(f));
  }
  if (first_key) throw InputError(file, line_no, "", "empty file: not a CDM");
  return out;
}

}  // namespace apsis::compute::cdm_detail
