#!/usr/bin/env bash
# How the nominal Minotaur-I 6DOF insertion moves with the integration of powered flight:
# RK4 at each `integrator.step_s`, and the adaptive method at each
# `integrator.relative_tolerance_6dof`, against RK4 at 1/800 s. Once as the mission file is
# (the actuators' deflection and slew-rate limits located as events), and once with every
# stage's TVC slew-rate limit lifted (2000 deg/s, never reached). Prints the insertion's
# geodetic altitude, mean altitude and inertial speed less the reference's.
#   bash scripts/study_6dof_convergence.sh
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --quiet --release --bin lvs
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
steps=(0.00125 0.0025 0.005 0.01 0.02 0.04 0.05 0.0625 0.08 0.1)
tolerances=(1e-8 1e-7 1e-6 2e-6 5e-6 1e-5)
lifted=()
for i in 0 1 2 3; do
    lifted+=(--set "vehicle.stage[$i].control.tvc_rate_max_deg_s=2000")
done
fly() { # kind name settings...
    local kind=$1 name=$2
    shift 2
    local extra=()
    [ "$kind" = lifted ] && extra=("${lifted[@]}")
    ./target/release/lvs run missions/minotaur1_sso.toml "$@" "${extra[@]}" \
        --out "$out/${kind}_$name" >/dev/null
}
for kind in as_is lifted; do
    for h in "${steps[@]}"; do
        fly "$kind" "rk4_$h" --set integrator.method=rk4 --set "integrator.step_s=$h"
    done
    for tol in "${tolerances[@]}"; do
        fly "$kind" "adaptive_$tol" --set integrator.method=adaptive \
            --set "integrator.relative_tolerance_6dof=$tol"
    done
done
python3 - "$out" "${steps[0]}" "${steps[@]:1}" -- "${tolerances[@]}" <<'PY'
import json, sys
out, ref_step = sys.argv[1], sys.argv[2]
rest = sys.argv[3:]
steps, tolerances = rest[: rest.index("--")], rest[rest.index("--") + 1 :]
def insertion(kind, name):
    return json.load(open(f"{out}/{kind}_{name}/summary.json"))["insertion"]
for kind, title in (("as_is", "as the mission file is"), ("lifted", "TVC rate limit lifted")):
    ref = insertion(kind, f"rk4_{ref_step}")
    print(f"{title}: insertion less RK4 at {ref_step} s")
    print(f"{'method':>16} {'alt m':>9} {'mean alt m':>11} {'v m/s':>9}")
    rows = [(f"rk4 {h} s", f"rk4_{h}") for h in steps]
    rows += [(f"adaptive {t}", f"adaptive_{t}") for t in tolerances]
    for label, name in rows:
        a = insertion(kind, name)
        print(f"{label:>16} {a['alt_geodetic_m'] - ref['alt_geodetic_m']:9.2f}"
              f" {a['mean_alt_m'] - ref['mean_alt_m']:11.2f}"
              f" {a['v_inertial_mps'] - ref['v_inertial_mps']:9.4f}")
    print()
PY
