#!/usr/bin/env bash
# Copy a benchmark folder into the repository, without what git does not keep:
#   bash benchmarks/archive.sh runs/bench-lunar benchmarks/runs/lunar_lander
# Finished runs keep spec.json, result.json and log.txt: everything `sb3-sail report` reads
# (result.json without its indentation, which is 40% of its size).
# Their policies, reward models and checkpoints stay behind (docs/reproduce.md says how to
# regenerate them), and so do TensorBoard logs (tb/). An unfinished run keeps its checkpoint/
# and best/, so that `sb3-sail benchmark --out DST` resumes it in the next session; commit it
# with `git add -f` (the folder is ignored) and drop it from the tree once the run is finished.
set -euo pipefail
src=$1 dst=$2
mkdir -p "$dst"
cp "$src/grid.json" "$dst/"
for spec in $(cd "$src" && find . -name spec.json); do
  run=$(dirname "$spec")
  mkdir -p "$dst/$run"
  cp "$src/$run/spec.json" "$dst/$run/"
  [ -f "$src/$run/log.txt" ] && cp "$src/$run/log.txt" "$dst/$run/"
  if [ -f "$src/$run/result.json" ]; then
    python3 -c 'import json, sys; json.dump(json.load(open(sys.argv[1])), open(sys.argv[2], "w"), separators=(",", ":"))' \
      "$src/$run/result.json" "$dst/$run/result.json"
    rm -rf "${dst:?}/$run/checkpoint" "${dst:?}/$run/best"
  else
    for part in checkpoint best; do
      if [ -d "$src/$run/$part" ]; then rm -rf "${dst:?}/$run/$part" && cp -r "$src/$run/$part" "$dst/$run/"; fi
    done
  fi
done
echo "$(find "$dst" -name result.json | wc -l) finished runs in $dst ($(du -sh "$dst" | cut -f1))"
