#!/usr/bin/env bash
# Regenerate every shipped artifact of both worlds from scratch, in dependency order, on this
# machine's cores:
#   detector weights + cards (litterlab train, per world), the validated rule's thresholds, sweep
#   records and sensor tables of every rule (litterlab calibrate, per world), the paper's T (litterlab infer-t, once, on scene 1 in the
#   paper's world; write its choice into litterlab/world/worlds.py PAPER_TEMPERATURE and rerun
#   from `retable`), the tables rebinned at that T (calibrate --from-sweep), the detectors' cards
#   at that T (train --skip-training), the paper's experiments in pipeline mode for each world
#   (litterlab figures --recompute), the preset sweeps (both worlds), the notebooks and the
#   figures. Each detector trains by its world's recipe (litterlab.detect.train.recipe: the seabed's
#   sonar 20 epochs, its masks chosen on validation). Measured on 2 cores (README, "Figures"):
#   training about 12 min (sonar, 8 epochs; the seabed's, 20, about 22) and 20-45 min (camera, 16)
#   per world, calibration 5-8 min per sensor and world, infer-t about
#   2 h (its pipeline stage 98 min), the experiments one to two hours per world.
#   Each step logs to logs/regenerate/STEP.log. After a kill, rerun with --from the step that was
#   running: finished steps are skipped, an experiment resumes its unfinished episodes from its
#   partial log, the sweeps resume their CSV tables and infer-t its partial log.
#   Usage: bash scripts/regenerate.sh [--from STEP]
#   (steps: train calibrate infer-t retable experiments sweeps notebooks figures)
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=.venv/bin
LOG=logs/regenerate
mkdir -p "$LOG"
steps=(train calibrate infer-t retable experiments sweeps notebooks figures)
from=${2:-train}
[ "${1:-}" = "--from" ] || from=train
run=false
for step in "${steps[@]}"; do
  [ "$step" = "$from" ] && run=true
  $run || continue
  echo "== $step ($(date +%H:%M))"
  case $step in
    train)
      for w in paper seabed; do
        for s in sonar camera; do
          $BIN/litterlab train --sensor "$s" --world "$w" --quiet > "$LOG/train_${s}_${w}.log" 2>&1
        done
      done ;;
    calibrate)
      for w in paper seabed; do
        $BIN/litterlab calibrate --sensor camera --world "$w" --quiet > "$LOG/calibrate_camera_$w.log" 2>&1 &
        $BIN/litterlab calibrate --sensor sonar --world "$w" --quiet > "$LOG/calibrate_sonar_$w.log" 2>&1 &
        wait
      done ;;
    infer-t)
      $BIN/litterlab infer-t --workers "$(nproc)" > "$LOG/infer_t.log" 2>&1 ;;
    retable)
      for w in paper seabed; do
        for s in sonar camera; do
          $BIN/litterlab calibrate --sensor "$s" --world "$w" --from-sweep --quiet >> "$LOG/retable.log" 2>&1
          $BIN/litterlab train --sensor "$s" --world "$w" --skip-training --quiet >> "$LOG/retable.log" 2>&1
        done
      done ;;
    experiments)
      for w in paper seabed; do
        $BIN/litterlab figures --world "$w" --recompute --workers "$(nproc)" > "$LOG/experiments_$w.log" 2>&1
      done ;;
    sweeps)
      for w in paper seabed; do
        for p in $($BIN/python -c "from litterlab.experiments.presets import PRESETS; print(*PRESETS)"); do
          $BIN/litterlab sweep --preset "$p" --world "$w" --workers "$(nproc)" --quiet >> "$LOG/sweeps.log" 2>&1
        done
      done ;;
    notebooks)
      make notebooks > "$LOG/notebooks.log" 2>&1 ;;
    figures)
      $BIN/litterlab figures > "$LOG/figures.log" 2>&1 ;;
  esac
done
echo "== done ($(date +%H:%M)); logs in $LOG"
