#!/usr/bin/env bash
# The main job: every stage that exists today, in sequence, on the embedded demo data.
#   bash run_all.sh            (outputs in out/)
set -euo pipefail
cd "$(dirname "$0")"
PY=${PYTHON:-python}
echo "== 1/2 convert_poses: demo tracks (SMPL-24 joints with planted swaps) -> fitted SMPL-24 poses"
$PY convert_poses.py --input demo/demo_tracks.npz --out out/demo_poses.npz
echo "== 2/2 filter_poses: rule / consistency / action filters per split"
$PY filter_poses.py --input out/demo_poses.npz --out out/demo_poses_filtered.npz \
    --actions demo/demo_actions.csv --figure out/demo_filter_pca.png
echo "== against what the demo planted"
$PY demo/score_demo.py --poses out/demo_poses.npz --filtered out/demo_poses_filtered.npz
echo "== outputs: out/demo_poses.npz (+ .report.json), out/demo_poses_filtered.npz, out/demo_filter_pca.png"
