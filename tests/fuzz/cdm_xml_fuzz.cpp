// Fuzz target: a CDM in XML (compute/ccsds/xml_lexer.cpp on pugixml, and the CDM builder),
// through the event, Foster's Pc and the JSON. The input is made XML by a leading '<' when it
// has none, so that every mutation reaches the XML lexer rather than the KVN one.
#include <string>

#include "tests/fuzz/cdm_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string text(apsis::fuzz::as_text(data, size));
  const size_t first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos || text[first] != '<') text.insert(0, "<");
  return apsis::fuzz::refuse_only_with_input_error([&] { apsis::fuzz::read_cdm_as_pc_does(text); });
}
