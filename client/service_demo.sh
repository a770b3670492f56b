#!/usr/bin/env bash
# The service end to end on the built-in default collection, on loopback only:
#   1. `cmaps demo` generates the default collection into build/demo, builds it
#      in-process and prints its accuracy against the ground truth;
#   2. cmaps-server starts on a free 127.0.0.1 port over a fresh data folder;
#   3. the collection is built again over RPC (meshes uploaded, with the initial maps of
#      step 1 as the user's own maps, so the matcher does not run twice), with progress;
#   4. a dense map is fetched, points looked up, a colour attribute transferred (with a
#      picture), the cycle statistics printed;
#   5. the server is stopped with SIGTERM (it drains and exits 0).
# Outputs go to build/demo/service/. Usage: bash client/service_demo.sh
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bin=build/bin
demo=build/demo
out=$demo/service

"$bin/cmaps" demo --dir "$demo"

rm -rf "$out"
mkdir -p "$out"
"$bin/cmaps-server" --listen 127.0.0.1:0 --data-dir "$out/data" >"$out/server.out" \
  2>"$out/server.log" &
server=$!
trap 'kill "$server" 2>/dev/null || true' EXIT
port=""
for _ in $(seq 300); do
  port=$(awk '/^port /{print $2}' "$out/server.out")
  [[ -n "$port" ]] && break
  kill -0 "$server" 2>/dev/null || { cat "$out/server.log" >&2; exit 1; }
  sleep 0.1
done
[[ -n "$port" ]] || { echo "service demo: the server did not start" >&2; exit 1; }
remote=("$bin/cmaps" --server "127.0.0.1:$port")
echo
echo "== cmaps-server listening on 127.0.0.1:$port (log: $out/server.log)"

echo "== build over RPC"
"$bin/cmaps" export --network "$demo/collection.cmaps" --initial --out "$out/initial_maps.csv" \
  >/dev/null
start=$(date +%s.%N)
"${remote[@]}" build --shapes "$demo" --initial-maps "$out/initial_maps.csv" \
  --collection demo --summary "$out/summary.json"
echo "built in $(awk -v s="$start" -v e="$(date +%s.%N)" 'BEGIN{printf "%.1f", e-s}') s"

echo "== a dense map: figure_00 -> figure_01, every vertex"
printf 'figure_00,figure_01\n' >"$out/pairs.txt"
"${remote[@]}" export --collection demo --level vertices --pairs "$out/pairs.txt" \
  --out "$out/figure_00_to_figure_01.csv"
head -4 "$out/figure_00_to_figure_01.csv"

echo "== lookups"
"${remote[@]}" lookup --collection demo --source figure_00 --target figure_05 \
  --vertex 0 100 1000

echo "== transfer: colours by position on figure_00, carried to figure_07"
awk 'NR == 2 {n = $1} NR > 2 && NR <= n + 2 {x[NR] = $1; y[NR] = $2; z[NR] = $3}
     END {
       minx = maxx = x[3]; miny = maxy = y[3]; minz = maxz = z[3]
       for (k in x) {
         if (x[k] < minx) minx = x[k]; if (x[k] > maxx) maxx = x[k]
         if (y[k] < miny) miny = y[k]; if (y[k] > maxy) maxy = y[k]
         if (z[k] < minz) minz = z[k]; if (z[k] > maxz) maxz = z[k]
       }
       print "vertex,red,green,blue"
       for (v = 0; v < n; ++v) {
         k = v + 3
         printf "%d,%.4f,%.4f,%.4f\n", v, (x[k] - minx) / (maxx - minx),
                (y[k] - miny) / (maxy - miny), (z[k] - minz) / (maxz - minz)
       }
     }' "$demo/figure_00.off" >"$out/figure_00_colors.csv"
"${remote[@]}" transfer --collection demo --source figure_00 --target figure_07 \
  --attribute "$out/figure_00_colors.csv" --kind color --out "$out/figure_07_colored.ply" \
  --target-mesh "$demo/figure_07.off" --source-mesh "$demo/figure_00.off" \
  --picture "$out/transfer.svg"

echo "== cycle statistics"
"${remote[@]}" stats --collection demo

echo "== stopping the server (SIGTERM)"
kill -TERM "$server"
wait "$server"
trap - EXIT
echo "server stopped (exit 0); outputs in $out/"
