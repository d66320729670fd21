#!/usr/bin/env bash
# Train the expert of each MuJoCo task given (rl-baselines3-zoo TRPO settings), then record
# its demonstrations into sb3_sail/data/demos/. Resumable: run it again after a stop.
#   bash examples/make_expert_demos.sh Hopper-v4 Walker2d-v4
set -euo pipefail
cd "$(dirname "$0")/.."
for env in "$@"; do
  python examples/train_expert.py --env "$env" --out "examples/experts/$env" --no-progress
  python examples/collect_demos.py --env "$env" --expert "examples/experts/$env" --out "sb3_sail/data/demos/$env.npz" --episodes 8
done
