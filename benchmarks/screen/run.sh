#!/usr/bin/env bash
# Runs the trap screening grids one after another (each resumable: run again to continue).
#   bash benchmarks/screen/run.sh OUT_ROOT NAME...
set -u
out=$1; shift
for name in "$@"; do
  sb3-sail benchmark --config "benchmarks/screen/$name.yaml" --out "$out/$name" --workers 2 --no-progress || true
done
