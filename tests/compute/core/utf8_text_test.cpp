// Tests of compute/core/utf8_text.h on the cases of RFC 3629 section 3 and Markus Kuhn's
// UTF-8 decoder stress test (overlong forms, surrogates, beyond U+10FFFF, cut sequences),
// and of the CDM reader's use of it (issue 15 item 6: a Latin-1 OBJECT_NAME made
// `apsis pc --json` exit 1).
#include "compute/core/utf8_text.h"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "compute/ccsds/cdm_reader.h"
#include "tests/support/shared.h"

namespace apsis::compute {
namespace {

TEST(Utf8Text, ValidTextIsKept) {
  for (const char* s : {"", "APSIS DEMO SAT", "\xC3\xA9t\xC3\xA9",  // été
                        "\xE2\x82\xAC",                             // U+20AC
                        "\xF0\x9D\x84\x9E",                         // U+1D11E
                        "\xEF\xBF\xBD", "\xF4\x8F\xBF\xBF"}) {      // U+FFFD, U+10FFFF
    EXPECT_FALSE(first_invalid_utf8(s)) << s;
    EXPECT_EQ(make_valid_utf8(s), s);
  }
}

TEST(Utf8Text, InvalidSequencesAreFoundAndReplaced) {
  struct Case {
    std::string text;
    size_t first_bad;
  };
  const Case cases[] = {
      {"SAT \xE9t\xE9", 4},     // Latin-1 é
      {"\xC0\xAF", 0},          // overlong '/'
      {"a\xE0\x80\xAF", 1},     // overlong, three bytes
      {"ab\xED\xA0\x80", 2},    // a UTF-16 surrogate, U+D800
      {"\xF4\x90\x80\x80", 0},  // U+110000, beyond Unicode
      {"xyz\xE2\x82", 3},       // cut short
      {"\x80", 0},              // a lone continuation byte
      {"ok\xFF", 2},            // never in UTF-8
  };
  for (const Case& c : cases) {
    const auto bad = first_invalid_utf8(c.text);
    ASSERT_TRUE(bad) << c.text;
    EXPECT_EQ(*bad, c.first_bad) << c.text;
    const std::string fixed = make_valid_utf8(c.text);
    EXPECT_FALSE(first_invalid_utf8(fixed)) << fixed;
    EXPECT_NE(fixed.find("\xEF\xBF\xBD"), std::string::npos) << fixed;
    EXPECT_NO_THROW((void)nlohmann::json(fixed).dump());
  }
  EXPECT_EQ(make_valid_utf8("SAT \xE9t\xE9"), "SAT \xEF\xBF\xBDt\xEF\xBF\xBD");
}

TEST(Utf8Text, CdmTextThatIsNotUtf8IsReplacedWithAWarning) {
  std::ifstream in(test::source_dir() / "data/events/default.cdm", std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const std::string name = "OBJECT_NAME                      = APSIS DEMO SAT";
  const size_t at = text.find(name);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, name.size(), "OBJECT_NAME = SAT \xE9t\xE9");  // Latin-1
  const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
  const Cdm c = parse_cdm(text, "latin1.cdm");
  EXPECT_EQ(c.objects[0].object_name, "SAT \xEF\xBF\xBDt\xEF\xBF\xBD");
  EXPECT_NO_THROW((void)nlohmann::json(c.objects[0].object_name).dump());
  bool warned = false;
  for (const auto& w : c.warnings) {
    warned |= w.find("latin1.cdm:" + std::to_string(line) + ": OBJECT_NAME: not UTF-8 text") == 0;
  }
  EXPECT_TRUE(warned) << "expected a warning naming latin1.cdm:" << line << ": OBJECT_NAME";
}

}  // namespace
}  // namespace apsis::compute
