#!/usr/bin/env bash
# The main job: every stage in sequence on the embedded demo data, ending with the results table.
#   bash run_all.sh              the long stages from the committed checkpoints (a few minutes)
#   bash run_all.sh --retrain    retrain the LocoVals (rollout labels by checkpoints/locomotion.pt, ~2.5 h) and both HTP models
# (How the humanoid itself was trained: checkpoints/README.md.) Outputs in out/.
set -euo pipefail
cd "$(dirname "$0")"
PY=${PYTHON:-python}
RETRAIN=0
[ "${1:-}" = "--retrain" ] && RETRAIN=1
ALPHA=1                                   # the EmLoco weight of the committed demo model
START=$(date +%s)

echo "== 1/6 convert_poses: demo tracks (SMPL-24 joints with planted swaps) -> fitted SMPL-24 poses"
$PY convert_poses.py --input demo/demo_tracks.npz --out out/demo_poses.npz
echo "== 2/6 filter_poses: rule / consistency / action filters per split"
$PY filter_poses.py --input out/demo_poses.npz --out out/demo_poses_filtered.npz \
    --actions demo/demo_actions.csv --figure out/demo_filter_pca.png
echo "== against what the demo planted"
$PY demo/score_demo.py --poses out/demo_poses.npz --filtered out/demo_poses_filtered.npz

echo "== 3/6 locomotion: the committed humanoid (checkpoints/locomotion.pt) on 20 generated paths"
$PY evaluate.py cases --source generator --n 20 --seed 1 --out out/demo_cases.npz
$PY evaluate.py locomotion --checkpoint checkpoints/locomotion.pt --cases out/demo_cases.npz \
    --out out/demo_locomotion.npz --film 0

LOCOVAL=checkpoints/locoval_traj_vel_pose.pt
HTP0=checkpoints/htp_demo_alpha0.pt
HTP1=checkpoints/htp_demo_emloco.pt
if [ $RETRAIN = 1 ]; then
    echo "== 4/6 train_locoval: label pairs by rollouts of the humanoid, train the LocoVals (traj, traj_vel; pose)"
    $PY train_locoval.py --config configs/train_locoval_committed.yaml --out-dir out/locoval
    $PY train_locoval.py --config configs/train_locoval_pose.yaml --out-dir out/locoval_pose
    LOCOVAL=out/locoval_pose/locoval_traj_vel_pose.pt
    echo "== 5/6 train_htp: 20 heads, alpha = 0 and EmLoco (alpha = $ALPHA)"
    HTP0=out/htp_demo_alpha0.pt; HTP1=out/htp_demo_emloco.pt
    $PY train_htp.py --config configs/htp_demo.yaml --heads 20 --locoval $LOCOVAL --alpha 0 --out $HTP0
    $PY train_htp.py --config configs/htp_demo.yaml --heads 20 --locoval $LOCOVAL --alpha $ALPHA --out $HTP1
else
    echo "== 4/6 LocoVal: committed $LOCOVAL (--retrain relabels and retrains it)"
    echo "== 5/6 HTP: committed $HTP0 and $HTP1 (--retrain retrains them)"
fi

echo "== 6/6 evaluate: test-split predictions, metrics, the LocoVal filter, figures"
for run in alpha0:$HTP0 emloco:$HTP1; do
    name=${run%%:*}; ckpt=${run#*:}
    $PY evaluate.py htp --checkpoint "$ckpt" --out "out/demo_pred_$name.npz"
    $PY evaluate.py metrics --predictions "out/demo_pred_$name.npz" --locoval $LOCOVAL \
        --lambdas "[0.4, 0.5, 0.8]" --figures "out/demo_figures_$name" --figure-lambda 0.4 \
        --out "out/demo_metrics_$name.json"
done
$PY evaluate.py table --metrics "[out/demo_metrics_alpha0.json, out/demo_metrics_emloco.json]" \
    --names "[baseline alpha=0, EmLoco alpha=$ALPHA]" --row-label model --mean false --out out/demo_results.md \
    --title "Demo test split, 20 heads: baseline, EmLoco, EmLoco + LocoVal filter"
echo "== outputs: out/demo_poses*.npz (+ reports), out/demo_filter_pca.png, out/demo_locomotion.npz (+ .film.png),"
echo "   out/demo_pred_*.npz, out/demo_metrics_*.json, out/demo_figures_*/ (per_step_error, samples,"
echo "   ade_by_score, ade_filter_box .png), out/demo_results.md"
echo "== run_all.sh finished in $(( $(date +%s) - START )) s"
