#!/bin/sh
# The issue's kill test, by hand (the ctest keeps a small one in nightly_test.cpp): EVENTS CASI
# LEO series events (4 CDMs each) and one bad CDM; a clean run; then KILLS runs of the same inbox
# on a second store, each killed with SIGKILL at a random moment, and a last run to the end;
# then `cmp` of every briefing, events.csv, summary.json and summary.pdf against the clean run,
# a dump of both stores compared (sqlite3), and a search for temporary files left behind.
# Usage: tests/nightly/kill_test.sh build/cli/apsis WORKDIR [EVENTS] [KILLS] [JOBS]
set -eu
apsis=$1; work=$2; events=${3:-500}; kills=${4:-20}; jobs=${5:-2}
export SOURCE_DATE_EPOCH=1797206400 MESA_SHADER_CACHE_DISABLE=true LP_NUM_THREADS=1
rm -rf "$work"; mkdir -p "$work"
"$apsis" casi --regime leo --series --count "$events" --seed 5 --first-lead 3 --last-lead 1.5 \
  --step-hours 12 -o "$work/inbox/leo" > /dev/null
printf 'CCSDS_CDM_VERS = 1.0\nCREATION_DATE = not a date\n' > "$work/inbox/bad.cdm"

t0=$(date +%s)
"$apsis" nightly "$work/inbox" -o "$work/clean" --jobs "$jobs" --no-progress > "$work/clean.log"
clean_s=$(( $(date +%s) - t0 ))
echo "clean run: $clean_s s: $(tail -1 "$work/clean.log")"
# Each run is killed after 0.5 to 1.5 times the clean run's time over KILLS, so the killed runs
# together cover the whole job (intake, decisions, briefings, commits) on a fast or a loaded
# machine alike; fixed 1-20 s delays only ever hit the intake of a 500-event inbox at load 12.
per=$(( clean_s / kills )); [ "$per" -ge 2 ] || per=2

i=0; killed=0
while [ "$i" -lt "$kills" ]; do
  i=$((i + 1))
  "$apsis" nightly "$work/inbox" -o "$work/killed" --jobs "$jobs" --no-progress \
    >> "$work/killed.log" 2>&1 &
  pid=$!
  sleep "$(awk -v s="$i" -v p="$per" 'BEGIN { srand(s); printf "%.2f", p * (0.5 + rand()) }')"
  if kill -9 "$pid" 2> /dev/null; then killed=$((killed + 1)); fi
  wait "$pid" 2> /dev/null || true
done
echo "$killed of $kills runs killed; $(grep -c '^event' "$work/killed.log") events decided by them"
"$apsis" nightly "$work/inbox" -o "$work/killed" --jobs "$jobs" --no-progress > "$work/last.log"
echo "last run: $(tail -1 "$work/last.log")"

status=0
for f in $(cd "$work/clean" && find . -name '*.pdf' -o -name '*.csv' -o -name '*.json' | sort); do
  cmp -s "$work/clean/$f" "$work/killed/$f" || { echo "differs: $f"; status=1; }
done
n_clean=$(cd "$work/clean" && find . -name '*.pdf' | wc -l)
n_killed=$(cd "$work/killed" && find . -name '*.pdf' | wc -l)
echo "PDFs: $n_clean clean, $n_killed after the kills"
[ "$n_clean" -eq "$n_killed" ] || status=1
left=$(find "$work/killed" -name '*.tmp-*' | wc -l)
echo "temporary files left: $left"
[ "$left" -eq 0 ] || status=1
dump() {
  # Schema 4 (the decision JSON in decision_documents), else schema 3, else the keys only.
  sqlite3 "$1" "SELECT event_id, primary_designator, secondary_designator, tca, tca_window_start,
    tca_window_end, first_seen, last_seen FROM events ORDER BY event_id;
    SELECT content_hash, path, parse_status, error, event_id, hex(sha3(content)) FROM cdm_files
      ORDER BY content_hash;
    SELECT d.event_id, d.verdict, d.pc, d.method, d.computed_at, hex(sha3(j.decision_json)),
      hex(sha3(d.summary_row)) FROM decisions d JOIN decision_documents j
      ON j.decision_id = d.decision_id WHERE d.decision_id = (SELECT MAX(x.decision_id)
      FROM decisions x WHERE x.event_id = d.event_id) ORDER BY d.event_id;
    SELECT event_id, kind, path, sha256 FROM outputs ORDER BY event_id, kind;" 2> /dev/null ||
  sqlite3 "$1" "SELECT event_id, primary_designator, secondary_designator, tca, tca_window_start,
    tca_window_end, first_seen, last_seen FROM events ORDER BY event_id;
    SELECT content_hash, path, parse_status, error, event_id FROM cdm_files ORDER BY content_hash;
    SELECT d.event_id, d.verdict, d.pc, d.method, d.computed_at, hex(sha3(d.decision_json))
      FROM decisions d WHERE d.decision_id = (SELECT MAX(x.decision_id) FROM decisions x
      WHERE x.event_id = d.event_id) ORDER BY d.event_id;
    SELECT event_id, kind, path, sha256 FROM outputs ORDER BY event_id, kind;" 2>&1 ||
  sqlite3 "$1" "SELECT event_id, tca FROM events ORDER BY event_id;
    SELECT content_hash, path, parse_status, error, event_id FROM cdm_files ORDER BY content_hash;
    SELECT event_id, kind, path, sha256 FROM outputs ORDER BY event_id, kind;"
}
dump "$work/clean/nightly.db" > "$work/clean.dump"
dump "$work/killed/nightly.db" > "$work/killed.dump"
if cmp -s "$work/clean.dump" "$work/killed.dump"; then
  echo "store dumps identical ($(wc -l < "$work/clean.dump") lines)"
else
  echo "store dumps differ"; diff "$work/clean.dump" "$work/killed.dump" | head; status=1
fi
[ "$status" -eq 0 ] && echo "kill test passed" || echo "kill test FAILED"
exit "$status"
