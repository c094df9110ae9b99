#!/usr/bin/env bash
# The main job: every stage that exists today, in sequence, on the embedded demo data.
#   bash run_all.sh            (outputs in out/)
set -euo pipefail
cd "$(dirname "$0")"
PY=${PYTHON:-python}
echo "== 1/3 convert_poses: demo tracks (SMPL-24 joints with planted swaps) -> fitted SMPL-24 poses"
$PY convert_poses.py --input demo/demo_tracks.npz --out out/demo_poses.npz
echo "== 2/3 filter_poses: rule / consistency / action filters per split"
$PY filter_poses.py --input out/demo_poses.npz --out out/demo_poses_filtered.npz \
    --actions demo/demo_actions.csv --figure out/demo_filter_pca.png
echo "== against what the demo planted"
$PY demo/score_demo.py --poses out/demo_poses.npz --filtered out/demo_poses_filtered.npz
echo "== 3/3 locomotion: the committed humanoid (checkpoints/locomotion.pt) on 20 generated paths"
$PY evaluate.py cases --source generator --n 20 --seed 1 --out out/demo_cases.npz
$PY evaluate.py locomotion --checkpoint checkpoints/locomotion.pt --cases out/demo_cases.npz \
    --out out/demo_locomotion.npz --film 0
echo "== outputs: out/demo_poses.npz (+ .report.json), out/demo_poses_filtered.npz, out/demo_filter_pca.png,"
echo "   out/demo_locomotion.npz (+ .summary.json, .film.png)"
