#!/usr/bin/env bash
# The main job of the README: installs what is missing, builds, and runs the shipped
# example (CANDIDE-3 -> Waters). Opens the studio when a display exists and the studio was
# built; otherwise runs the same job headless and writes its results to out/example/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash packaging/setup-debian.sh
cmake --preset default >/dev/null
cmake --build --preset default -j "$(nproc)"

out=out/example
mkdir -p "$out"
bin=build/bin
project=resources/pipelines/candide3-to-waters.fmproj
if [ -n "${DISPLAY:-}" ] && [ -x "$bin/facemap-studio" ] && [ -f "$project" ]; then
  exec "$bin/facemap-studio" "$project"
fi
if [ -f "$project" ] && "$bin/facemap" run --help >/dev/null 2>&1; then
  exec "$bin/facemap" run "$project" -o "$out"
fi
# Until the pipeline runner exists: the same steps, one command each.
"$bin/facemap" info candide3
"$bin/facemap" info waters
"$bin/facemap" extract candide3 -o "$out/candide3.expressions.json"
"$bin/facemap" extract waters -o "$out/waters.expressions.json"
echo "results in $out/"
