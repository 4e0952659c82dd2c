#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli/nightly/nightly.h"
#include "compute/core/atomic_file.h"
#include "compute/core/input_error.h"
#include "compute/core/read_file.h"
#include "report/nightly/summary.h"
#include "report/template/report_pipeline.h"
#include "store/sha256.h"

namespace apsis::cli {

namespace fs = std::filesystem;

namespace {

bool counts_as_nightly(const store::RunRecord& r) {
  return r.label == kNightlyRunLabel || r.label == kSummaryRunLabel;
}

// The last completed nightly (an unsharded run or a summary) before run `before`.
std::optional<store::RunRecord> completed_nightly_before(store::Store& st, int64_t before) {
  for (auto r = st.last_completed_run(before); r; r = st.last_completed_run(r->run_id)) {
    if (counts_as_nightly(*r)) return r;
    if (r->run_id <= 1) break;
  }
  return std::nullopt;
}

// The event's row: the one stored with its latest decision (schema 4: a few hundred bytes the
// listing returns, so a summary of 2,000 events reads neither files nor decision JSON); for a
// decision stored without it, the file the run wrote beside its briefing when it is the one
// recorded for the latest decision (same hash), else built again from the stored decision
// (about 1 MB of JSON to parse).
report::SummaryRow row_of(store::Store& st, const std::string& out, const store::EventSummary& e) {
  const std::string id = e.event.event_id;
  if (!e.latest->summary_row.empty()) {
    return report::summary_row_from_json(nlohmann::json::parse(e.latest->summary_row),
                                         st.url() + ": summary row of event " + id);
  }
  for (const store::OutputRecord& r : st.outputs_of_event(id)) {
    if (r.kind != "row" || r.decision_id != e.latest->decision_id) continue;
    const fs::path p = fs::path(out) / r.path;
    std::error_code ec;
    if (!fs::is_regular_file(p, ec)) break;
    const std::string text = compute::read_input_file(p.string(), 16u << 20, "summary row");
    if (store::sha256_hex(text) != r.sha256) break;
    return report::summary_row_from_json(nlohmann::json::parse(text), p.string());
  }
  const auto d = st.latest_decision(id);
  report::SummaryRow row = report::summary_row(nlohmann::json::parse(d->decision_json), id, id);
  for (const store::OutputRecord& r : st.outputs_of_event(id)) {
    if (r.kind == "brief" && r.decision_id == d->decision_id) row.brief = r.path;
  }
  return row;
}

}  // namespace

int write_nightly_summary(store::Store& st, const std::string& out) {
  const std::vector<store::EventSummary> events = st.events_with_latest_verdict();
  // "What changed" compares with the last completed nightly before the run that took the
  // latest decisions: a summary written again, or a rerun with nothing new, shows the same
  // changes; a run killed and rerun compares with the same baseline as an uninterrupted one.
  int64_t last_deciding_run = 0;
  std::string latest_cdm;
  for (const auto& e : events) {
    if (e.latest) last_deciding_run = std::max(last_deciding_run, e.latest->run_id);
    latest_cdm = std::max(latest_cdm, e.event.last_seen);
  }
  std::map<std::string, std::string> before;
  if (last_deciding_run > 0) {
    if (const auto base = completed_nightly_before(st, last_deciding_run)) {
      before = st.verdicts_as_of_run(base->run_id);
    }
  }
  report::SummaryInput in;
  // "Now" of the summary (closed events, time to TCA): SOURCE_DATE_EPOCH, else the latest CDM's
  // creation date: never the clock, so the same store gives the same bytes.
  const char* sde = std::getenv("SOURCE_DATE_EPOCH");
  compute::Epoch ref;
  if (sde) {
    ref = compute::epoch_from_unix(std::strtoll(sde, nullptr, 10));
  } else if (const auto e = compute::parse_epoch(latest_cdm)) {
    ref = *e;
  }
  in.reference_date = ref.iso(0);
  in.document_date = report::document_date(ref.unix_seconds());
  for (const auto& e : events) {
    in.cdm_files += e.cdm_count;
    if (!e.latest) continue;
    report::SummaryEvent se;
    se.row = row_of(st, out, e);
    if (const auto it = before.find(e.event.event_id); it != before.end()) {
      se.previous_verdict = it->second;
    }
    in.events.push_back(std::move(se));
  }
  for (const store::CdmRecord& b : st.bad_cdms()) {
    in.bad_cdms.push_back({b.path, b.error});
    ++in.cdm_files;
  }
  // summary.json is written last, after the PDF and the CSV it describes: when it already holds
  // what this summary would write and the other two are there, they show this input too (a
  // summary killed before its JSON left a JSON that differs, or none), so they are left as they
  // are. A rerun with nothing new spent most of its time on the summary PDF (about 0.4 s of
  // CPU for 500 events, its sparklines and table, 40 % of the rerun). The PDF also depends on
  // the apsis version and the template, which the JSON does not name: after changing either,
  // delete summary.json (or run nightly-summary into an empty folder) to lay it out again.
  const fs::path json_path = fs::path(out) / "summary.json";
  const report::SummaryFiles tables = report::make_summary_tables(in);
  {
    std::error_code ec;
    if (fs::is_regular_file(fs::path(out) / "summary.pdf", ec) &&
        fs::is_regular_file(fs::path(out) / "events.csv", ec) &&
        fs::is_regular_file(json_path, ec) && fs::file_size(json_path, ec) == tables.json.size() &&
        compute::read_input_file(json_path.string(), tables.json.size() + 1, "summary") ==
            tables.json &&
        compute::read_input_file((fs::path(out) / "events.csv").string(), tables.csv.size() + 1,
                                 "summary") == tables.csv) {
      return static_cast<int>(in.events.size());
    }
  }
  const report::SummaryFiles f = report::make_summary(in);
  // What a summary killed while writing left behind ("<name>.tmp-<pid>"): one summary runs at a
  // time (the caller holds the run or summary lock), so none of these is being written.
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(out, ec)) {
    const std::string name = e.path().filename().string();
    if (name.find(".tmp-") != std::string::npos &&
        (name.rfind("summary.", 0) == 0 || name.rfind("events.csv", 0) == 0)) {
      fs::remove(e.path(), ec);
    }
  }
  write_file_atomically((fs::path(out) / "summary.pdf").string(), f.pdf);
  write_file_atomically((fs::path(out) / "events.csv").string(), f.csv);
  write_file_atomically(json_path.string(), f.json);
  return static_cast<int>(in.events.size());
}

}  // namespace apsis::cli
