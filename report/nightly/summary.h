// report/nightly/summary.h: what the nightly job tells the shift first: counts by verdict, the
// events ranked by verdict then Pc with what changed since the last completed run and a
// sparkline of each event's Pc history, and the bad CDMs with their errors. Written three ways
// from the same rows: summary.pdf (templates/nightly/summary.md), summary.json and events.csv.
#pragma once
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "report/template/markdown_layout.h"

namespace apsis::report {

// One event as the summary shows it, taken from its decision's JSON (summary_row).
struct SummaryRow {
  std::string event_id;            // sanitised designators and TCA (compute/history/event_key.h)
  std::string verdict;             // green | yellow | red
  std::string primary, secondary;  // designators (free text from the CDM)
  std::string primary_name, secondary_name;  // OBJECT_NAME (free text from the CDM)
  std::string tca;                           // ISO UTC
  double miss_m = 0;                         // [m]
  double pc = 0;                             // the deciding Pc [-]
  std::string method;                        // the method that decided
  std::optional<double> pc_box_max;          // maximum over the realistic box [-]
  std::string trend;                         // rising | falling | no clear trend | ...
  double trend_slope = 0;                    // d log10 Pc / d t [1/d]
  int cdm_count = 0;                         // CDMs of the event
  std::vector<std::pair<std::string, double>> pc_history;  // (creation date ISO, Pc [-])
  double yellow = 1e-7, red = 1e-4;                        // the decision's thresholds [-]
  std::string brief;  // the briefing's path relative to OUT, or ""
};

// The row of a decision (compute::to_json(Decision), as `apsis decide --json` prints it).
// Throws InputError naming `source` when a key is missing.
SummaryRow summary_row(const nlohmann::json& decision, const std::string& event_id,
                       const std::string& source = "decision");
nlohmann::json to_json(const SummaryRow& row);
// The inverse of to_json (the row files the nightly job keeps beside each briefing).
SummaryRow summary_row_from_json(const nlohmann::json& j, const std::string& source);

struct SummaryEvent {
  SummaryRow row;
  std::optional<std::string> previous_verdict;  // at the last completed run (none: new)
};

struct BadCdm {
  std::string path;   // as found in the inbox
  std::string error;  // "FILE:LINE: message"
};

struct SummaryInput {
  std::vector<SummaryEvent> events;
  std::vector<BadCdm> bad_cdms;
  int cdm_files = 0;           // CDM files recorded, good and bad
  std::string reference_date;  // ISO UTC: "now" of the summary (TCAs before it are closed)
  int64_t document_date = 0;   // the PDF's date [s since 1970]
};

struct SummaryOptions {
  std::string template_dir;  // holds summary.md; empty = the bundled templates/nightly
};

struct SummaryFiles {
  std::string pdf, json, csv;
};

// What changed since the last completed run: "closed" (TCA before the reference date), "new"
// (no previous verdict), "escalated", "de-escalated" or "unchanged".
std::string change_of(const SummaryEvent& e, const std::string& reference_date);

// The events ranked (red, yellow, green; then Pc, largest first; then event id), closed events
// last in the same order.
std::vector<SummaryEvent> ranked(std::vector<SummaryEvent> events,
                                 const std::string& reference_date);

// The three files. Nothing here reads a clock: the same input gives the same bytes.
SummaryFiles make_summary(const SummaryInput& input, const SummaryOptions& options = {});
// summary.json and events.csv only (pdf left empty): a few milliseconds where the PDF of 2,000
// events takes over a second, for a caller that only needs to know whether they changed.
SummaryFiles make_summary_tables(const SummaryInput& input);

// One CSV field (RFC 4180 quoting; a field that a spreadsheet would run as a formula, starting
// with = + - @ or a tab, gets a leading apostrophe: the names are free text from CDMs).
std::string csv_field(const std::string& text);

}  // namespace apsis::report
