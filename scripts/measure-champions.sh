#!/usr/bin/env bash
# Re-measures every figure docs/RESULTS.md quotes for the shipped genomes, one JSON line each, into
# docs/data/measurements.jsonl, and writes the switching traces the plots use (docs/data/switch-*.csv).
#   scripts/measure-champions.sh        (about a minute; then: npx tsx scripts/plot-results.ts)
set -euo pipefail
cd "$(dirname "$0")/.."
g=public/genomes
out=docs/data/measurements.jsonl
: > "$out"
a() { node bin/arachne.mjs "$@"; }
tag() { node -e "const l=require('fs').readFileSync(0,'utf8').trim();console.log(JSON.stringify({measure:process.argv[1],command:process.argv[2],...JSON.parse(l)}))" "$1" "$2"; }
run() { local name="$1"; shift; a "$@" --json | tag "$name" "npx arachne $*" >> "$out"; }
# From the exact rest pose (the file records a perturbed start, restNoise 0.05) and with no stall stop.
rest=(--sim restNoise=0 --stall-stop 0)
run walker-10s replay $g/arachne-walker.json --seconds 10 "${rest[@]}"
run walker-60s replay $g/arachne-walker.json --seconds 60 "${rest[@]}"
run walker-recorded replay $g/arachne-walker.json
run stander-60s replay $g/arachne-stander.json --seconds 60
run robust-walker-10s replay $g/arachne-walker-robust.json
run robust-walker-60s replay $g/arachne-walker-robust.json --seconds 60 --no-lead
run turn-left-10s replay $g/arachne-turn-left.json --seconds 10 --sim restNoise=0
run turn-left-30s replay $g/arachne-turn-left.json --seconds 30 --sim restNoise=0
run turn-right-10s replay $g/arachne-turn-right.json --seconds 10 --sim restNoise=0
run turn-right-30s replay $g/arachne-turn-right.json --seconds 30 --sim restNoise=0
run session1-walker-10s replay docs/data/session1-walker.json --seconds 10 --trace docs/data/height-session1-leaper.csv
a replay $g/arachne-walker.json --seconds 10 "${rest[@]}" --trace docs/data/height-arachne-walker.csv > /dev/null
a replay $g/arachne-walker-robust.json --seconds 10 --no-lead --trace docs/data/height-arachne-walker-robust.csv > /dev/null
# Robustness: the same 8 perturbed starts (restNoise 0.05 rad on the rest targets) for every controller.
noisy=(--seeds 8 --seed 2 --sim restNoise=0.05 --stall-stop 0 --workers 2)
run walkers-noisy-60s rank $g/arachne-walker.json $g/arachne-walker-robust.json "${noisy[@]}" --seconds 60
run standers-noisy-60s rank $g/arachne-stander.json $g/arachne-stander-robust.json "${noisy[@]}" --seconds 60
run turners-noisy-30s rank $g/arachne-turn-left.json $g/arachne-turn-right.json "${noisy[@]}" --seconds 30
# The paper's champions in paper mode (their files record it: the original's insertion order, its
# masses and gain 1; the walker without fall termination), and in JSON order for comparison.
run original-walker-10s replay $g/original-walker.json --seconds 10
run original-walker-60s replay $g/original-walker.json --seconds 60
run original-walker-json-order-60s replay $g/original-walker.json --seconds 60 --sim insertionOrder=json
run original-walker-noisy-60s rank $g/original-walker.json --seeds 4 --seed 2 --sim restNoise=0.01 --seconds 60 --workers 2
run original-stander-60s replay $g/original-stander.json --seconds 60
run original-stander-json-order-60s replay $g/original-stander.json --seconds 60 --sim insertionOrder=json
run switch-independent switch --stand $g/arachne-stander.json --walk $g/arachne-walker.json --interval 5 --duration 65 --trace docs/data/switch-independent.csv
run switch-robust switch --stand $g/arachne-stander.json --walk $g/arachne-walker-robust.json --interval 5 --duration 65 --trace docs/data/switch-robust.csv
run switch-paper-mode switch --stand $g/original-stander.json --walk $g/original-walker.json --interval 5 --duration 65 --trace docs/data/switch-paper-mode.csv
echo "wrote $out ($(wc -l < "$out") measurements)"
