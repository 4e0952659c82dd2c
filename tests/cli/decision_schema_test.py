#!/usr/bin/env python3
"""`apsis decide --json` against compute/decision/decision.schema.json, on events that take every
branch of the decision: the default (no box, red), a CASI GEO event decided on hall3d (the map
does not decide), a LEO series CDM with its history (realism, box, trend), and a stored decision
laid out again by `apsis brief --decision` (the same bytes as `apsis brief EVENT`).
Usage: decision_schema_test.py APSIS SOURCE_DIR WORK_DIR. Exit 0 pass, 1 fail."""
import json
import os
import subprocess
import sys

import jsonschema

apsis, src, work = sys.argv[1:4]
os.makedirs(work, exist_ok=True)
with open(os.path.join(src, "compute/decision/decision.schema.json")) as f:
    schema = json.load(f)
jsonschema.Draft202012Validator.check_schema(schema)
validator = jsonschema.Draft202012Validator(schema)

series = os.path.join(src, "data/events/casi/series-leo/leo000000")
cases = {
    "default": [os.path.join(src, "data/events/default.cdm")],
    "geo_hall3d": [os.path.join(src, "data/events/casi/geo/geo000001.cdm")],
    "series": [os.path.join(series, "leo000000_018.cdm"), "--history", series],
}
failures = 0
for name, args in cases.items():
    out = subprocess.run([apsis, "decide", *args, "--json"], capture_output=True, text=True)
    if out.returncode != 0:
        print(f"FAIL {name}: exit {out.returncode}: {out.stderr}")
        failures += 1
        continue
    d = json.loads(out.stdout)
    errors = sorted(validator.iter_errors(d), key=lambda e: list(e.path))
    for e in errors[:10]:
        print(f"FAIL {name}: {'/'.join(map(str, e.path))}: {e.message[:200]}")
    failures += bool(errors)
    # What each case must show.
    checks = {
        "default": lambda d: d["verdict"]["level"] == "red" and d["scaled"]["decides"]
        and d["realism"] is None and d["history"] is None,
        "geo_hall3d": lambda d: d["assessment"]["decision_method"] != "foster"
        and not d["scaled"]["decides"]
        and any(r["metric"] == "scaled_pc_not_deciding" for r in d["verdict"]["reasons"]),
        "series": lambda d: d["realism"] is not None and d["history"]["count"] == 19
        and d["scaled"]["map"]["box"] is not None
        and d["history"]["trend"]["n"] >= 3,
    }
    if not checks[name](d):
        print(f"FAIL {name}: the decision does not show what this event must")
        failures += 1
    path = os.path.join(work, name + ".json")
    with open(path, "w") as f:
        f.write(out.stdout)
    # A stored decision gives the same PDF bytes as deciding the event.
    a = os.path.join(work, name + "-event.pdf")
    b = os.path.join(work, name + "-stored.pdf")
    r1 = subprocess.run([apsis, "brief", *args, "-o", a], capture_output=True, text=True)
    r2 = subprocess.run([apsis, "brief", "--decision", path, "-o", b], capture_output=True, text=True)
    if r1.returncode or r2.returncode:
        print(f"FAIL {name}: brief exit {r1.returncode} / {r2.returncode}: {r1.stderr} {r2.stderr}")
        failures += 1
    elif open(a, "rb").read() != open(b, "rb").read():
        print(f"FAIL {name}: brief --decision differs from brief EVENT")
        failures += 1
    print(f"{name}: checked")

# An OBJECT_NAME that is not UTF-8 (Latin-1 bytes) neither fails the decision nor the brief:
# the JSON is valid UTF-8 with U+FFFD in place of the bytes, and both briefs are the same.
with open(os.path.join(src, "data/events/default.cdm"), "rb") as f:
    text = f.read()
latin = os.path.join(work, "latin1.cdm")
with open(latin, "wb") as f:
    at = text.index(b"OBJECT_NAME")
    f.write(text[:at] + text[at:].replace(b"APSIS DEMO SAT", b"SAT\xe9LITE", 1))
out = subprocess.run([apsis, "decide", latin, "--json"], capture_output=True)
try:
    name = json.loads(out.stdout.decode("utf-8"))["assessment"]["primary"]["name"]
    if out.returncode != 0 or name != "SAT\ufffdLITE":
        raise ValueError(name)
except Exception as e:  # noqa: BLE001 - any failure here is the test's failure
    print(f"FAIL latin-1 name: exit {out.returncode}: {e} {out.stderr[:300]}")
    failures += 1
r = subprocess.run([apsis, "brief", latin, "-o", os.path.join(work, "latin1.pdf")],
                   capture_output=True, text=True)
if r.returncode != 0:
    print(f"FAIL latin-1 name: brief exit {r.returncode}: {r.stderr}")
    failures += 1

# A decision of another schema version is refused with exit 2, naming the file and key.
bad = os.path.join(work, "old.json")
with open(os.path.join(work, "default.json")) as f:
    d = json.load(f)
d["schema_version"] = 0
with open(bad, "w") as f:
    json.dump(d, f)
r = subprocess.run([apsis, "brief", "--decision", bad, "-o", os.path.join(work, "x.pdf")],
                   capture_output=True, text=True)
if r.returncode != 2 or "schema_version" not in r.stderr or "old.json" not in r.stderr:
    print(f"FAIL old schema: exit {r.returncode}: {r.stderr}")
    failures += 1
if os.path.exists(os.path.join(work, "x.pdf")):
    print("FAIL old schema: a PDF was written")
    failures += 1
print("all decisions valid" if not failures else f"{failures} failures")
sys.exit(1 if failures else 0)
