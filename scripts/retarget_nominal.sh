#!/usr/bin/env bash
# Regenerates the Minotaur-I nominal (missions/minotaur1_sso.toml) the way it was made: by
# `lvs target` from a deliberately detuned start, tests/fixtures/minotaur1_detuned_start.txt
# (stage-3 final pitch 2.1 deg high, stage-4 ignition 1.6 s early, stage-4 attitude and
# steering inclination off). The result does not depend on the file's own values of the free
# parameters, so running this again rewrites the file byte for byte; tests/val_targeting.rs
# checks that the committed file is this output.
#
# The files that carry copies of the tuned values (the guided and maximum-payload missions,
# the keyed-steering test and study) get the new values in place of the old ones, so that a
# change that moves the tuned values in their last digits leaves every copy consistent.
#   bash scripts/retarget_nominal.sh
set -euo pipefail
cd "$(dirname "$0")/.."
copies=(missions/minotaur1_sso_guided.toml missions/minotaur1_sso_max_payload.toml
    tests/steering_on_events.rs scripts/study_keyed_steering.sh)
# The tuned values, from the file's "# lvs-target:   KEY = START -> VALUE" lines.
tuned() { sed -n 's/^# lvs-target:   [^ ]* = [^ ]* -> \(.*\)$/\1/p' missions/minotaur1_sso.toml; }
before=$(tuned)
sets=()
while IFS= read -r line; do
    [ -n "$line" ] && sets+=(--set "$line")
done < tests/fixtures/minotaur1_detuned_start.txt
cargo run --quiet --release --bin lvs -- target missions/minotaur1_sso.toml "${sets[@]}" \
    --out missions/minotaur1_sso.toml
after=$(tuned)
python3 - "$before" "$after" "${copies[@]}" <<'PY'
import sys
before, after, files = sys.argv[1].split(), sys.argv[2].split(), sys.argv[3:]
changes = [(old, new) for old, new in zip(before, after) if old != new]
for path in files:
    text = original = open(path).read()
    for old, new in changes:
        text = text.replace(old, new)
    if text != original:
        open(path, "w").write(text)
        print(f"updated the tuned values in {path}")
PY
