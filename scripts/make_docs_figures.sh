#!/usr/bin/env bash
# Regenerates the README's figures (docs/*.png) with lvs's own plots: the Minotaur-I
# nominal flight (6DOF), the paper's study (`lvs sweep --all`), a 200-sample Monte Carlo
# (seed 3) and a 1000-sample one with the falls (seed 3, `--impacts`: the impact maps). The
# same data give the same bytes; crates/lv-cli/tests/plot.rs checks that the committed
# nominal figures are current.
#   bash scripts/make_docs_figures.sh
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --quiet --release --bin lvs
lvs=target/release/lvs
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$lvs" run --out "$work/run" --plot > /dev/null
"$lvs" sweep --all --out "$work/sweep" --plot > /dev/null
"$lvs" mc --samples 200 --seed 3 --out "$work/mc" --plot > /dev/null
"$lvs" mc --samples 1000 --seed 3 --impacts --out "$work/mc_impacts" --plot > /dev/null
mkdir -p docs
for f in altitude velocity flight_path_angle loads attitude ground_track; do
    cp "$work/run/$f.png" "docs/nominal_$f.png"
done
cp "$work/sweep/sweep_altitude.png" "$work/sweep/sweep_tornado.png" docs/
cp "$work/mc/mc_histograms.png" "$work/mc/mc_perigee_apogee.png" docs/
cp "$work/mc_impacts/mc_impacts.png" docs/
ls -l docs
