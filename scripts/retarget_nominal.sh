#!/usr/bin/env bash
# Regenerates the Minotaur-I nominal (missions/minotaur1_sso.toml) the way it was made: by
# `lvs target` from a deliberately detuned start, tests/fixtures/minotaur1_detuned_start.txt
# (stage-3 final pitch 2.1 deg high, stage-4 ignition 1.6 s early, stage-4 attitude and
# steering inclination off). The result does not depend on the file's own values of the free
# parameters, so running this again rewrites the file byte for byte; tests/val_targeting.rs
# checks that the committed file is this output.
#   bash scripts/retarget_nominal.sh
set -euo pipefail
cd "$(dirname "$0")/.."
sets=()
while IFS= read -r line; do
    [ -n "$line" ] && sets+=(--set "$line")
done < tests/fixtures/minotaur1_detuned_start.txt
cargo run --quiet --release --bin lvs -- target missions/minotaur1_sso.toml "${sets[@]}" \
    --out missions/minotaur1_sso.toml
