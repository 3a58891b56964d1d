#!/usr/bin/env bash
# Regenerate every shipped artifact from scratch, in dependency order, on this machine's cores:
#   detector weights + cards (litterlab train), sensor tables (litterlab calibrate), the paper's
#   experiments (litterlab figures --recompute), the preset sweeps (litterlab sweep --preset),
#   the notebooks and the figures. Measured on 2 cores (issue 13's seabed, coastal water): training
#   about 27 min (the two detectors side by side; the camera 16 epochs, the sonar 8), calibration
#   4-5 min, `figures --recompute` (the paper's experiments in pipeline mode, claims_map, the
#   detectors' rule reports and the preset sweeps) about 1 h 15 min (README, "Figures"; the five
#   pipeline-mode experiments are 64 min).
#   Each step logs to logs/regenerate/STEP.log. After a kill, rerun with --from the step that was
#   running: finished steps are skipped, an experiment resumes its unfinished episodes from its
#   partial log, and the sweeps step resumes its CSV tables (figures --recompute reruns the
#   experiments' preset sweeps from scratch).
#   Usage: bash scripts/regenerate.sh [--from STEP]   (steps: train calibrate experiments sweeps notebooks figures)
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=.venv/bin
LOG=logs/regenerate
mkdir -p "$LOG"
steps=(train calibrate experiments sweeps notebooks figures)
from=${2:-train}
[ "${1:-}" = "--from" ] || from=train
run=false
for step in "${steps[@]}"; do
  [ "$step" = "$from" ] && run=true
  $run || continue
  echo "== $step ($(date +%H:%M))"
  case $step in
    train)  # the two detectors side by side, one core each
      LITTERLAB_TORCH_THREADS=1 $BIN/litterlab train --sensor camera --quiet > "$LOG/train_camera.log" 2>&1 &
      LITTERLAB_TORCH_THREADS=1 $BIN/litterlab train --sensor sonar --quiet > "$LOG/train_sonar.log" 2>&1 &
      wait ;;
    calibrate)
      $BIN/litterlab calibrate --sensor camera --quiet > "$LOG/calibrate_camera.log" 2>&1 &
      $BIN/litterlab calibrate --sensor sonar --quiet > "$LOG/calibrate_sonar.log" 2>&1 &
      wait ;;
    experiments)
      $BIN/litterlab figures --recompute --workers "$(nproc)" > "$LOG/experiments.log" 2>&1 ;;
    sweeps)
      for p in alpha bounds layouts planners reach; do
        $BIN/litterlab sweep --preset "$p" --workers "$(nproc)" --quiet >> "$LOG/sweeps.log" 2>&1
      done ;;
    notebooks)
      make notebooks > "$LOG/notebooks.log" 2>&1 ;;
    figures)
      $BIN/litterlab figures > "$LOG/figures.log" 2>&1 ;;
  esac
done
echo "== done ($(date +%H:%M)); logs in $LOG"
