#!/bin/sh
# Regenerates data/events/casi, the bundled CASI family: four events a regime and one LEO CDM
# series, all from `apsis casi` with fixed seeds. A test (Cli.CasiFamilyIsReproduced) runs this
# into a scratch folder and compares every byte with the checked-in files.
#   data/generate/make_casi_family.sh [APSIS [OUT]]   (run from the repository root)
set -eu
apsis=${1:-build/cli/apsis}
out=${2:-data/events/casi}
rm -rf "$out"
for regime in leo meo geo heo; do
  "$apsis" casi --regime "$regime" --count 4 --seed 2027 -o "$out/$regime" >/dev/null
done
"$apsis" casi --study data/casi/series-leo.toml -o "$out/series-leo" >/dev/null
echo "$out"
