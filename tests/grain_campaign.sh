#!/bin/bash
# The 3.5 mm convergence runs of issue 14 (docs/resolution.md), one seed at a
# time: each seed's lunar target and then its GSL Earth test, so that a session
# that ends midway leaves whole pairs. A script, not a test.
#
#   bash tests/grain_campaign.sh [SEED ...]        # default: 1 2 3 4, then the whole study
#
# It runs the code of the campaign's pinned commit from a worktree ($PIN,
# made if missing), so that main's scene code can move without re-keying the
# kept runs; each seed's sweep writes into docs/resolution/grain-3.5mm, which
# keeps its finished runs (its .gitignore), and a last sweep of the whole study
# finds them all done and leaves the folder's study.yaml the whole study's.
# Finished runs are not committed by this script: `git add docs/resolution/grain-3.5mm`.
set -euo pipefail
MAIN=$(cd "$(dirname "$0")/.." && pwd)
PIN=${PIN:-/work/pin}
COMMIT=0bb4ead
OUT=$MAIN/docs/resolution/grain-3.5mm
[ -d "$PIN" ] || git -C "$MAIN" worktree add --detach "$PIN" "$COMMIT"
[ "$(git -C "$PIN" rev-parse --short=7 HEAD)" = "$COMMIT" ] || { echo "$PIN is not at $COMMIT" >&2; exit 2; }
mkdir -p "$MAIN/runs/beds"

sweep() {  # sweep STUDY: the pinned code, its templates, the shared bed cache
  (cd "$PIN" && GSLRUN_BED_CACHE="$MAIN/runs/beds" PYTHONPATH="$PIN" "$MAIN/.venv/bin/python" -c \
    "from gslrun import cli; cli.app()" sweep "$1" -j 1 --ranks 2 --timeout 14400 --output "$OUT")
}

seeds=("$@")
[ ${#seeds[@]} -gt 0 ] || seeds=(1 2 3 4)
for s in "${seeds[@]}"; do
  one="$PIN/studies/convergence/grain-3.5mm-seed$s.yaml"
  sed -e "s/^seeds: 4$/seeds: [$s]/" "$PIN/studies/convergence/grain-3.5mm.yaml" > "$one"
  grep -q "^seeds: \[$s\]$" "$one" || { echo "could not set the seed in $one" >&2; exit 2; }
  echo "$(date +%T) seed $s"
  sweep "$one"
done
# all four asked for: the whole study, every run found done
[ $# -gt 0 ] || sweep "$PIN/studies/convergence/grain-3.5mm.yaml"
