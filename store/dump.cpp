// store/dump.cpp: the canonical dump, through the Store interface only (so both backends dump
// alike by construction).
#include "store/dump.h"

#include <cstdio>
#include <sstream>

#include "store/sha256.h"

namespace apsis::store {
namespace {

// Printable ASCII as is (backslash doubled), every other byte as \xHH: any bytes, one line.
std::string escaped(const std::string& bytes) {
  std::string out;
  for (unsigned char c : bytes) {
    if (c == '\\') {
      out += "\\\\";
    } else if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      char hex[5];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      out += hex;
    }
  }
  return out;
}

void dump_cdm(std::ostream& out, const char* tag, const CdmRecord& c) {
  out << tag << ' ' << c.content_hash << " path=" << escaped(c.path)
      << " originator=" << escaped(c.originator) << " message_id=" << escaped(c.message_id)
      << " created=" << c.creation_date << " status=" << c.parse_status
      << " error=" << escaped(c.error) << " event=" << c.event_id
      << " content=" << (c.content.empty() ? std::string("-") : sha256_hex(c.content)) << '\n';
}

}  // namespace

std::string canonical_dump(Store& store) {
  std::ostringstream out;
  for (const auto& summary : store.events_with_latest_verdict()) {
    const auto& e = summary.event;
    out << "event " << e.event_id << " primary=" << escaped(e.primary)
        << " secondary=" << escaped(e.secondary) << " tca=" << e.tca
        << " window=" << e.tca_window_start << ".." << e.tca_window_end << " seen=" << e.first_seen
        << ".." << e.last_seen << '\n';
    for (const auto& c : store.cdms_of_event(e.event_id)) dump_cdm(out, "  cdm", c);
    int n = 0;
    for (const auto& d : store.decisions_of_event(e.event_id)) {
      char pc[32];
      std::snprintf(pc, sizeof pc, "%.17g", d.pc);
      out << "  decision " << n++ << " verdict=" << d.verdict << " pc=" << pc
          << " method=" << d.method << " computed_at=" << d.computed_at
          << " json=" << sha256_hex(d.decision_json)
          << " row=" << (d.summary_row.empty() ? std::string("-") : sha256_hex(d.summary_row))
          << " cdms=";
      for (std::size_t i = 0; i < d.cdm_hashes.size(); ++i)
        out << (i ? "," : "") << d.cdm_hashes[i];
      out << '\n';
    }
    for (const auto& o : store.outputs_of_event(e.event_id))
      out << "  output " << o.kind << " path=" << escaped(o.path) << " sha256=" << o.sha256 << '\n';
  }
  for (const auto& c : store.bad_cdms()) dump_cdm(out, "bad", c);
  return out.str();
}

}  // namespace apsis::store
