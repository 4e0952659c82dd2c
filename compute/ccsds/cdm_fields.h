// compute/ccsds/cdm_fields.h (internal to the reader): the keyword = value fields that the KVN
// and XML lexers produce and the CDM builder interprets.
#pragma once
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace apsis::compute::cdm_detail {

enum class Section { header = 0, relative = 1, object1 = 2, object2 = 3 };
inline constexpr int kSections = 4;
const char* section_name(Section s);

struct Field {
  std::string key;
  std::string value;                // trimmed
  std::optional<std::string> unit;  // the text in brackets / the units attribute, when given
  int line = 0;
};

struct Comment {
  std::string text;
  int line = 0;
};

struct Fields {
  std::array<std::vector<Field>, kSections> fields;
  std::array<std::vector<Comment>, kSections> comments;
  std::array<int, kSections> section_line{};  // line where each section starts (0 if absent)
  std::vector<std::string> warnings;          // "FILE:LINE: KEYWORD: message"
};

// Keywords of the header and of the relative metadata/data (CDM tables 3-1 and 3-2), which the
// KVN lexer uses to place lines into sections.
bool is_header_keyword(std::string_view key);
bool is_relative_keyword(std::string_view key);

// Lexers: throw InputError on malformed syntax. `file` is used in messages.
Fields lex_kvn(std::string_view text, const std::string& file);
Fields lex_xml(std::string_view text, const std::string& file);

}  // namespace apsis::compute::cdm_detail
