#!/bin/bash
# The 3.5 mm convergence runs of issue 14 (docs/results/grain-size.md), one seed at a
# time: each seed's lunar target, then its GSL Earth test. A script, not a test.
#
#   bash scripts/grain_campaign.sh [SEED ...]     # default: 1 2 3 4, then the whole study and its figures
#   bash scripts/grain_campaign.sh compare SEED ...   # compare the finished seeds named, print their point
#
# It runs main's code (the campaign ran on f62c163, whose runs gslrun.store.keys
# vouches for as SCENE_VERSION 1: docs/explanation/keys.md); each seed's
# sweep writes into docs/resolution/grain-3.5mm, which keeps its finished
# runs (its .gitignore). A seed's sweep writes its own
# study.yaml there; the script puts the whole study's back (HEAD's), which a
# last sweep of the whole study also leaves. Finished runs are not committed
# by this script: `git add docs/resolution/grain-3.5mm/runs/KEY`.
set -euo pipefail
MAIN=$(cd "$(dirname "$0")/.." && pwd)
OUT=$MAIN/docs/resolution/grain-3.5mm
STUDY=$MAIN/studies/convergence/grain-3.5mm.yaml
mkdir -p "$MAIN/runs/beds"
trap 'rm -f "$MAIN"/studies/convergence/grain-3.5mm-seed*.yaml' EXIT  # seeds_study's files

gslrun() {  # gslrun ARGS: main's code, the shared bed cache
  (cd "$MAIN" && GSLRUN_BED_CACHE="$MAIN/runs/beds" "$MAIN/.venv/bin/gslrun" "$@")
}
# 2 ranks a run, one run at a time. On 1 rank a 3.5 mm seed's target side (bed and run) took
# some 3.5 h, more than a session (its 257k-grain processes ran at two thirds of the 2-rank
# throughput per core); since 0a47f8f a bed poured on 2 ranks has its grains placed on one
# (no loose band where the ranks meet), and since 840d704 the wheel deck is cut across the
# width (both ranks busy); docs/results/grain-size.md, "The four sizes".
sweep() { gslrun sweep "$1" -j 1 --ranks 2 --timeout 14400 --output "$OUT"; }
whole_study_back() {  # the folder's study.yaml is the whole study's (a seed's sweep wrote its own)
  git -C "$MAIN" checkout HEAD -- docs/resolution/grain-3.5mm/study.yaml 2>/dev/null || true
}
seeds_study() {  # seeds_study NAME SEED...: the study with only those seeds, beside it (removed on exit)
  local name=$1; shift
  local file="$MAIN/studies/convergence/grain-3.5mm-$name.yaml" list
  list=$(IFS=,; echo "$*" | sed 's/,/, /g')
  sed -e "s/^seeds: 4$/seeds: [$list]/" "$STUDY" > "$file"
  grep -q "^seeds: \[$list\]$" "$file" || { echo "could not set the seeds in $file" >&2; exit 2; }
  echo "$file"
}

if [ "${1:-}" = compare ]; then  # the seeds named, finished: their comparison and their convergence point
  shift
  [ $# -gt 0 ] || { echo "name the finished seeds to compare" >&2; exit 2; }
  one=$(seeds_study "seeds$(IFS=; echo "$*")" "$@")
  gslrun compare "$one" --output "$OUT"
  whole_study_back
  # the point is read from the report; its study.yaml gives only the grain
  (cd "$MAIN" && .venv/bin/python scripts/convergence_table.py --csv docs/resolution/grain-3.5mm)
  exit 0
fi

seeds=("$@")
[ ${#seeds[@]} -gt 0 ] || seeds=(1 2 3 4)
for s in "${seeds[@]}"; do
  one=$(seeds_study "seed$s" "$s")
  echo "$(date +%T) seed $s"
  sweep "$one"
  whole_study_back
done
# all four asked for: the whole study, every run found done, then its figures
if [ $# -eq 0 ]; then
  sweep "$STUDY"
  gslrun compare "$STUDY" --output "$OUT"
  (cd "$MAIN" && .venv/bin/python scripts/convergence_table.py docs/resolution/grain-3.5mm)
  (cd "$MAIN" && .venv/bin/python scripts/convergence_table.py --csv docs/resolution/grain-3.5mm)
fi
