#!/usr/bin/env bash
# Copy a benchmark folder into the repository, without what git does not need:
#   bash benchmarks/archive.sh runs/bench-lunar benchmarks/runs/lunar_lander
# Finished runs keep spec, result, log, best/ (the policy and reward snapshot that `report` and
# `evaluate` use) and checkpoint/ without its reward model (the final policy); unfinished runs
# keep their whole checkpoint/, so `sb3-sail benchmark --out DST` resumes them in the next
# session. TensorBoard logs (tb/) stay behind.
set -euo pipefail
src=$1 dst=$2
mkdir -p "$dst"
cp "$src/grid.json" "$dst/"
for spec in $(cd "$src" && find . -name spec.json); do
  run=$(dirname "$spec")
  mkdir -p "$dst/$run"
  cp "$src/$run/spec.json" "$dst/$run/"
  [ -f "$src/$run/log.txt" ] && cp "$src/$run/log.txt" "$dst/$run/"
  for part in best checkpoint; do
    if [ -d "$src/$run/$part" ]; then rm -rf "${dst:?}/$run/$part" && cp -r "$src/$run/$part" "$dst/$run/"; fi
  done
  if [ -f "$src/$run/result.json" ]; then
    cp "$src/$run/result.json" "$dst/$run/"
    rm -f "$dst/$run/checkpoint/reward.pt"
  fi
done
echo "$(find "$dst" -name result.json | wc -l) finished runs in $dst ($(du -sh "$dst" | cut -f1))"
