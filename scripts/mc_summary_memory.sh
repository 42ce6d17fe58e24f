#!/usr/bin/env bash
# Peak memory of the Monte Carlo summary of a million samples (issue 17, goal 4):
#   bash scripts/mc_summary_memory.sh [SAMPLES]
# Flying a million 6DOF samples takes hours, so the rows are synthetic: `lvs mc` is started
# to write the study's stamp and header, stopped, and its file completed with SAMPLES rows
# of plausible values; `lvs mc --resume` then finds the study complete and only computes
# mc_summary.json from the file, under /usr/bin/time. Prints the peak resident set.
set -euo pipefail
cd "$(dirname "$0")/.."
samples=${1:-1000000}
cargo build --quiet --release -p lv-cli
lvs=${CARGO_TARGET_DIR:-target}/release/lvs
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
args=(mc --samples "$samples" --seed 1 --dof 3 --threads 1 --out "$dir")
"$lvs" "${args[@]}" >/dev/null 2>&1 &
pid=$!
while [ ! -s "$dir/mc.csv.partial" ]; do sleep 0.05; done
kill "$pid" 2>/dev/null || true
wait "$pid" 2>/dev/null || true
python3 - "$dir" "$samples" <<'EOF'
import random, sys
d, n = sys.argv[1], int(sys.argv[2])
header = open(f"{d}/mc.csv.partial").readline().rstrip("\n").split(",")
rng = random.Random(1)
with open(f"{d}/mc.csv", "w") as f:
    f.write(",".join(header) + "\n")
    for i in range(n + 1):
        cells = []
        for c in header:
            if c == "sample":
                cells.append(str(i))
            elif c == "status":
                cells.append("orbit" if rng.random() < 0.97 else "suborbital")
            elif c == "within_limits":
                cells.append("true" if rng.random() < 0.9 else "false")
            elif c == "reason":
                cells.append("")
            else:
                cells.append(repr(rng.gauss(741300.0, 2000.0)))
        f.write(",".join(cells) + "\n")
EOF
rm -f "$dir/mc.csv.partial"
echo "mc.csv: $(($(wc -l <"$dir/mc.csv") - 1)) rows, $(du -m "$dir/mc.csv" | cut -f1) MB"
/usr/bin/time -f "summary: %e s wall, peak resident set %M kB" \
    "$lvs" "${args[@]}" --resume >/dev/null
python3 -c "import json,sys; s=json.load(open(sys.argv[1])); print('samples in the summary:', s['samples'])" \
    "$dir/mc_summary.json"
