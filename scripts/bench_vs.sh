#!/usr/bin/env bash
# This working tree against another revision, on the same work and the same machine:
#   bash scripts/bench_vs.sh REV [RUNS] [BENCH ...]
# REV is built in a git worktree (target/bench-vs/<rev>, with its own target folder). Then:
# 1. whole-process runs, alternating (A B A B ...), RUNS pairs (default 21): `lvs run` of the
#    nominal Minotaur-I in 6DOF and 3DOF, and of every mission in missions/bench/, in 3DOF
#    (REV flies this tree's file when it reads it, else its own copy of the file: the same
#    flight as that revision wrote it);
# 2. the criterion benches named (default: environment flight sweep; `none`: no benches),
#    each run on REV and then on this tree, in PASSES alternating passes (default 2).
# It prints, per item, each side's median and the median of the pairwise ratios REV / this
# (above 1: this tree is faster); for the benches also each side's fastest pass. Where
# valgrind is installed it also counts each whole-process case's instructions, once a side
# (exact, whatever the noise; BENCH_VS_INSTRUCTIONS=0 leaves them out). Timing
# noise on a shared machine is large: read the ratios, not single runs, and never put these
# numbers in a test. On a noisy machine many short passes beat two long ones, e.g.
#   BENCH_VS_PASSES=12 BENCH_VS_MEASURE_S=1.5 bash scripts/bench_vs.sh REV 21 flight
# (BENCH_VS_MEASURE_S: criterion's measurement time per bench, s, with a 0.5 s warm-up).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
rev=${1:?usage: bash scripts/bench_vs.sh REV [RUNS] [BENCH ...]}
runs=${2:-21}
shift $(($# < 2 ? $# : 2))
benches=("$@")
[ ${#benches[@]} -gt 0 ] || benches=(environment flight sweep)

short=$(git rev-parse --short "$rev")
wt="$root/target/bench-vs/$short"
if [ ! -d "$wt" ]; then
    git worktree add --detach "$wt" "$rev" >/dev/null
fi
target_here=${CARGO_TARGET_DIR:-$root/target}
echo "building $short (in $wt) and this tree (release)" >&2
(cd "$wt" && CARGO_TARGET_DIR="$wt/target" cargo build --quiet --release -p lv-cli)
cargo build --quiet --release -p lv-cli
lvs_rev="$wt/target/release/lvs"
lvs_here="$target_here/release/lvs"

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# Whole-process cases: a name, the arguments after `lvs` for REV and for this tree.
cases=("nominal_6dof|run --dof 6|run --dof 6" "nominal_3dof|run --dof 3|run --dof 3")
for m in missions/bench/*.toml; do
    [ -e "$m" ] || continue
    here="run $root/$m --dof 3"
    if "$lvs_rev" check "$root/$m" >/dev/null 2>&1; then
        cases+=("$(basename "$m" .toml)_3dof|$here|$here")
    elif [ -e "$wt/$m" ] && "$lvs_rev" check "$wt/$m" >/dev/null 2>&1; then
        echo "$m: $short flies its own copy of the file" >&2
        cases+=("$(basename "$m" .toml)_3dof|run $wt/$m --dof 3|$here")
    else
        echo "skipping $m: $short cannot read it" >&2
    fi
done

python3 - "$lvs_rev" "$lvs_here" "$runs" "$work" "$short" "${cases[@]}" <<'EOF'
import os, re, shutil, statistics, subprocess, sys, time
lvs_rev, lvs_here, runs, work, short = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4], sys.argv[5]
def wall(binary, args, out):
    t0 = time.perf_counter()
    subprocess.run([binary, *args, "--out", out], check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - t0
print(f"whole process, {runs} alternating pairs ({short} vs this tree)")
print(f"{'case':<28} {short + ' ms':>12} {'this ms':>10} {'ratio':>8}")
for case in sys.argv[6:]:
    name, args_rev, args_here = case.split("|")
    a, b = [], []
    for i in range(runs + 1):
        ta = wall(lvs_rev, args_rev.split(), f"{work}/a")
        tb = wall(lvs_here, args_here.split(), f"{work}/b")
        if i > 0:  # the first pair warms the file cache
            a.append(ta)
            b.append(tb)
    ratio = statistics.median(x / y for x, y in zip(a, b))
    print(f"{name:<28} {1e3 * statistics.median(a):>12.2f} {1e3 * statistics.median(b):>10.2f} {ratio:>8.2f}")

# Instructions, when valgrind is installed: each side's whole process (every thread) once
# under cachegrind without its cache model. Exact and repeatable, whatever the machine's
# noise, though not a time (a cache miss or a system call counts as nothing).
if shutil.which("valgrind") and os.environ.get("BENCH_VS_INSTRUCTIONS", "1") != "0":
    def instructions(binary, args, out):
        done = subprocess.run(
            ["valgrind", "--tool=cachegrind", "--cache-sim=no", "--cachegrind-out-file=/dev/null",
             binary, *args, "--out", out],
            check=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        refs = re.search(r"I\s+refs:\s+([\d,]+)", done.stderr)
        return int(refs.group(1).replace(",", ""))
    print(f"\nwhole process, instructions (valgrind; {short} vs this tree)")
    print(f"{'case':<28} {short + ' M':>12} {'this M':>10} {'ratio':>8}")
    for case in sys.argv[6:]:
        name, args_rev, args_here = case.split("|")
        a = instructions(lvs_rev, args_rev.split(), f"{work}/a")
        b = instructions(lvs_here, args_here.split(), f"{work}/b")
        print(f"{name:<28} {a / 1e6:>12.2f} {b / 1e6:>10.2f} {a / b:>8.3f}")
EOF

[ "${benches[*]}" != none ] || exit 0
passes=${BENCH_VS_PASSES:-2}
timing=()
[ -z "${BENCH_VS_MEASURE_S:-}" ] || timing=(--warm-up-time 0.5 --measurement-time "$BENCH_VS_MEASURE_S")
# Criterion: each side saves one baseline per pass (vs1, vs2, ...); medians read from
# estimates.json. Old baselines of more passes are cleared first.
rm -rf "$wt"/target/criterion/*/*/vs[0-9]* "$target_here"/criterion/*/*/vs[0-9]*
rm -rf "$wt"/target/criterion/*/vs[0-9]* "$target_here"/criterion/*/vs[0-9]*
for bench in "${benches[@]}"; do
    for pass in $(seq 1 "$passes"); do
        (cd "$wt" && CARGO_TARGET_DIR="$wt/target" cargo bench --quiet --bench "$bench" -- \
            "${timing[@]}" --save-baseline "vs$pass" >/dev/null 2>&1) ||
            echo "$short has no bench $bench" >&2
        cargo bench --quiet --bench "$bench" -- "${timing[@]}" --save-baseline "vs$pass" \
            >/dev/null 2>&1
    done
done
python3 - "$wt/target/criterion" "$target_here/criterion" "$short" "$passes" <<'EOF'
import json, pathlib, statistics, sys
rev_dir, here_dir, short = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2]), sys.argv[3]
passes = int(sys.argv[4])
def medians(root):
    """Per bench, its median of each pass, by pass number."""
    out = {}
    for f in root.glob("**/vs*/estimates.json"):
        name = str(f.parent.parent.relative_to(root))
        median = json.loads(f.read_text())["median"]["point_estimate"]
        out.setdefault(name, {})[f.parent.name] = median
    return out
a, b = medians(rev_dir), medians(here_dir)
print(f"\ncriterion medians, {passes} alternating passes each ({short} vs this tree)")
print(f"{'bench':<44} {short:>12} {'this':>12} {'ratio':>8} {'fastest':>23}")
def shown(ns):
    return f"{ns / 1e6:.3f} ms" if ns >= 1e5 else f"{ns:.1f} ns"
for name in sorted(set(a) & set(b)):
    pairs = sorted(set(a[name]) & set(b[name]))
    ra = [a[name][p] for p in pairs]
    rb = [b[name][p] for p in pairs]
    ratio = statistics.median(x / y for x, y in zip(ra, rb))
    fastest = f"{shown(min(ra))} / {shown(min(rb))}"
    print(f"{name:<44} {shown(statistics.median(ra)):>12} {shown(statistics.median(rb)):>12} "
          f"{ratio:>8.3f} {fastest:>23}")
for name in sorted(set(b) - set(a)):
    print(f"{name:<44} {'-':>12} {shown(statistics.median(b[name].values())):>12}")
EOF
