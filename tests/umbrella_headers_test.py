#!/usr/bin/env python3
"""Each layer's umbrella header (compute/compute.h, render/render.h, report/report.h) lists every
public header of its layer, so a newcomer sees all the rooms at once. Detail headers of a topic
(those that say `// detail:` in their first comment line) are exempt.
Usage: umbrella_headers_test.py SOURCE_DIR. Exit 0 when every header is listed."""
import os
import sys

top = sys.argv[1]
missing = []
for layer in ("compute", "render", "report"):
    umbrella = os.path.join(top, layer, layer + ".h")
    listed = open(umbrella, encoding="utf-8").read()
    for root, _, files in os.walk(os.path.join(top, layer)):
        for f in sorted(files):
            if not f.endswith(".h"):
                continue
            rel = os.path.relpath(os.path.join(root, f), top)
            if rel == os.path.join(layer, layer + ".h"):
                continue
            first = open(os.path.join(top, rel), encoding="utf-8").readline()
            if "detail:" in first:
                continue
            if f'#include "{rel}"' not in listed:
                missing.append((umbrella, rel))
for umbrella, rel in missing:
    print(f"{os.path.relpath(umbrella, top)}: does not list {rel}")
print(f"umbrella headers: {len(missing)} public headers missing")
sys.exit(1 if missing else 0)
