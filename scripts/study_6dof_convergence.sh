#!/usr/bin/env bash
# How the nominal Minotaur-I 6DOF insertion moves with the powered RK4 step
# (`integrator.step_s`), against a run at 1/800 s: once as the mission file is, and once with
# every stage's TVC slew-rate limit lifted (2000 deg/s, never reached), which takes the kink
# of the actuator's rate limit out of the equations. Prints, per step, the insertion's
# geodetic altitude, mean altitude and inertial speed less the reference's.
#   bash scripts/study_6dof_convergence.sh
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --quiet --release --bin lvs
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
steps=(0.00125 0.0025 0.005 0.01 0.02 0.04 0.05 0.0625 0.08 0.1)
lifted=()
for i in 0 1 2 3; do
    lifted+=(--set "vehicle.stage[$i].control.tvc_rate_max_deg_s=2000")
done
for h in "${steps[@]}"; do
    ./target/release/lvs run missions/minotaur1_sso.toml --set "integrator.step_s=$h" \
        --out "$out/as_is_$h" >/dev/null
    ./target/release/lvs run missions/minotaur1_sso.toml --set "integrator.step_s=$h" \
        "${lifted[@]}" --out "$out/lifted_$h" >/dev/null
done
python3 - "$out" "${steps[@]}" <<'EOF'
import json, sys
out, steps = sys.argv[1], sys.argv[2:]
def insertion(kind, h):
    return json.load(open(f"{out}/{kind}_{h}/summary.json"))["insertion"]
for kind, title in (("as_is", "as the mission file is"), ("lifted", "TVC rate limit lifted")):
    ref = insertion(kind, steps[0])
    print(f"{title}: insertion less RK4 at {steps[0]} s")
    print(f"{'step_s':>8} {'alt m':>9} {'mean alt m':>11} {'v m/s':>9}")
    for h in steps[1:]:
        a = insertion(kind, h)
        print(f"{h:>8} {a['alt_geodetic_m'] - ref['alt_geodetic_m']:9.2f}"
              f" {a['mean_alt_m'] - ref['mean_alt_m']:11.2f}"
              f" {a['v_inertial_mps'] - ref['v_inertial_mps']:9.4f}")
    print()
EOF
