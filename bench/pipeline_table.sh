#!/usr/bin/env bash
# The build pipeline's stage seconds and peak memory, from the meshes alone, on the
# default collection at several sizes and on FAUST-20 (when ../shared/data is there),
# as a markdown table beside the paper's Table 1 timings (issue 11). Each build is one
# `cmaps demo` or `cmaps build` process under /usr/bin/time -v; the stage seconds are
# the summary's stage_seconds. Usage: bash bench/pipeline_table.sh [N...] (default
# 10 20 50 100); CMAPS=path/to/cmaps, OUT=folder (default build/pipeline_table).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
cmaps=${CMAPS:-build/bin/cmaps}
out=${OUT:-build/pipeline_table}
sizes=("$@")
((${#sizes[@]})) || sizes=(10 20 50 100)
faust=../shared/data/faust5k
mkdir -p "$out"

# row NAME SUMMARY TIME_LOG: one table row from a summary and a time -v log.
row() {
  python3 - "$1" "$2" "$3" <<'EOF'
import json, re, sys
name, summary, log = sys.argv[1:]
s = json.load(open(summary))["stage_seconds"]
rss = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", open(log).read())[1])
wall = re.search(r"Elapsed \(wall clock\) time.*: (\S+)", open(log).read())[1]
sync = s["soft_maps"] + s["joint_maps"] + s["network"] + s["index"]
cells = [s["preprocess"], s["initial_maps"], s["soft_maps"], s["joint_maps"],
         s["network"] + s["index"], sync]
print(f"| {name} | " + " | ".join(f"{c:.1f}" for c in cells) +
      f" | {wall} | {rss / 1024:.0f} |")
EOF
}

echo "load average at start: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "| collection | preprocess s | initial maps s | soft maps s | joint maps s |" \
     "network + index s | synchronisation s (paper's Timing) | wall | peak MB |"
echo "|---|---|---|---|---|---|---|---|---|"
for n in "${sizes[@]}"; do
  dir="$out/demo$n"
  /usr/bin/time -v "$cmaps" demo --shapes "$n" --dir "$dir" --quiet \
    >"$dir.log" 2>"$dir.time" || { echo "demo --shapes $n failed: $dir.time" >&2; exit 1; }
  row "default, n = $n" "$dir/summary.json" "$dir.time"
done
if [[ -d $faust ]]; then
  shapes=$(ls "$faust"/tr_reg_0[01]?.off | head -20)
  # shellcheck disable=SC2086  # one word per mesh
  /usr/bin/time -v "$cmaps" build --shapes $shapes --out "$out/faust20.cmaps" \
    --summary "$out/faust20.json" --quiet 2>"$out/faust20.time"
  row "FAUST-20 (5k vertices)" "$out/faust20.json" "$out/faust20.time"
fi
echo "load average at end: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "paper, Table 1 (n = 18-20, synchronisation only, BIM initial maps not included):" \
     "34-287 s; n = 71 (SCAPE): 255 s; n = 86 / 111: 981 / 1423 s"
