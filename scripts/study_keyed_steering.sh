#!/usr/bin/env bash
# The paper's one-at-a-time study (lvs sweep --all) of the Minotaur-I mission twice: with
# the upper-stage pitch programs on the clock (the mission file, the paper's comparison) and
# keyed to each stage's ignition (stage 2's and stage 3's programs from their ignitions, the
# stage-4 attitude from its ignition). Prints each study's summary table; the README's table
# is its output.
#   bash scripts/study_keyed_steering.sh [DOF]     (DOF 6, the default, or 3)
set -euo pipefail
cd "$(dirname "$0")/.."
dof="${1:-6}"
cargo build --quiet --release --bin lvs
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
python3 - "$out/keyed.toml" <<'EOF'
import sys
text = open("missions/minotaur1_sso.toml").read()
clock = '''[[flight.steering]]
start_s = 62.0
law = { type = "pitch_program", time_s = [62.0, 130.0, 201.0], pitch_deg = [50.0731, 31.2447, -7.102986767499593] }

[[flight.steering]]
start_s = 490.0
law = { type = "local_horizontal", pitch_offset_deg = -7.102871482504709 }'''
# The same commands at the nominal's event times (62, 130, 201 s; stage 4 at 500.56 s),
# keyed to the ignitions. Phase order keeps the targeting's key paths: the stage-3
# program is phase 2, the stage-4 attitude phase 3, the stage-2 program phase 4.
keyed = '''[[flight.steering]]
start = { event = "ignition", stage = 3 }
law = { type = "pitch_program", time_s = [0.0, 35.5, 71.0], pitch_deg = [31.2447, 12.06886421, -7.102986767499593] }

[[flight.steering]]
start = { event = "ignition", stage = 4 }
law = { type = "local_horizontal", pitch_offset_deg = -7.102871482504709 }

[[flight.steering]]
start = { event = "ignition", stage = 2 }
law = { type = "pitch_program", time_s = [0.0, 68.0], pitch_deg = [50.0731, 31.2447] }'''
assert clock in text
text = text.replace(clock, keyed).replace('"minotaur1/', '"' + __import__("os").getcwd() + '/missions/minotaur1/')
open(sys.argv[1], "w").write(text)
EOF
echo "== upper-stage steering on the clock (missions/minotaur1_sso.toml), ${dof}DOF"
target/release/lvs sweep missions/minotaur1_sso.toml --all --dof "$dof" --out "$out/clock" | sed -n '1,15p'
echo
echo "== upper-stage steering keyed to each stage's ignition, ${dof}DOF"
target/release/lvs sweep "$out/keyed.toml" --all --dof "$dof" --out "$out/keyed" | sed -n '1,15p'
