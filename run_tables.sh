#!/usr/bin/env bash
# The README's result tables, each from its own command (outputs in out/tables/, tables in results/).
#   bash run_tables.sh demo       EmLoco vs alpha = 0 on the demo data (K = 1 and K = 20), 3 seeds
#   bash run_tables.sh demo_ablations   meanMSE vs minMSE (K = 20) and momentary observation (2 frames)
#   bash run_tables.sh eth_ucy_zero_shot   zero-shot LocoVal filter of a 20-head predictor per
#                                 leave-one-out split (alpha = 0)
#   bash run_tables.sh eth_ucy_emloco      EmLoco vs alpha = 0 on zara1 and hotel, 20 heads, 3 seeds
#   bash run_tables.sh eth_ucy    both ETH/UCY tables
#   bash run_tables.sh readme     copy results/*.md into README.md between its table markers
# (demo and eth_ucy end with `readme` too, so the README always shows what the commands wrote)
# lambda_: the seed's 0.75 / 0.8 / 0.85, and 0.5 / 0.4, in the range our LocoVal's scores take
# (checkpoints/README.md: the humanoid it learned from follows real paths with plausibility ~0.45).
# ETH/UCY is read from $ETH_UCY (default ../shared/data/eth_ucy). Needs the committed LocoVal
# checkpoints (checkpoints/locoval_*.pt) and, for demo, out/demo_poses_filtered.npz (run_all.sh).
set -euo pipefail
cd "$(dirname "$0")"
PY=${PYTHON:-python}
ETH_UCY=${ETH_UCY:-../shared/data/eth_ucy}
ALPHA=${ALPHA:-1}                       # the chosen EmLoco weight (see results/demo_alpha.md)
mkdir -p out/tables results

demo() {
    [ -f out/demo_poses_filtered.npz ] || { echo "run_tables: run bash run_all.sh first (out/demo_poses_filtered.npz)"; exit 1; }
    $PY train_htp.py --config configs/htp_demo.yaml --alphas "[0, 0.1, $ALPHA]" --seeds "[0, 1, 2]" \
        --sweep-dir out/tables/demo_k1
    cp out/tables/demo_k1/table.md results/demo_alpha.md
    $PY train_htp.py --config configs/htp_demo.yaml --heads 20 --alphas "[0, $ALPHA]" --seeds "[0, 1, 2]" \
        --sweep-dir out/tables/demo_k20
    cp out/tables/demo_k20/table.md results/demo_k20.md
}

demo_ablations() {
    [ -f out/demo_poses_filtered.npz ] || { echo "run_tables: run bash run_all.sh first (out/demo_poses_filtered.npz)"; exit 1; }
    $PY train_htp.py --config configs/htp_demo.yaml --heads 20 --loss mean --alphas "[0, $ALPHA]" \
        --seeds "[0, 1, 2]" --sweep-dir out/tables/demo_k20_meanmse
    cp out/tables/demo_k20_meanmse/table.md results/demo_k20_meanmse.md
    $PY train_htp.py --config configs/htp_demo.yaml --obs-frames 2 --alphas "[0, $ALPHA]" --seeds "[0, 1, 2]" \
        --sweep-dir out/tables/demo_momentary
    cp out/tables/demo_momentary/table.md results/demo_momentary.md
}

check_eth_ucy() {
    [ -d "$ETH_UCY" ] || { echo "run_tables: ETH/UCY not found at $ETH_UCY (set ETH_UCY=...)"; exit 1; }
}

eth_ucy_zero_shot() {
    check_eth_ucy
    local names=() files=()
    for scene in eth hotel univ zara1 zara2; do
        local out=out/tables/eth_ucy/$scene
        mkdir -p "$out"
        $PY train_htp.py --config configs/htp_eth_ucy.yaml --data "$ETH_UCY/$scene" --out "$out/htp.pt"
        $PY evaluate.py htp --checkpoint "$out/htp.pt" --out "$out/pred.npz"
        # eth: its rows are 0.24 s apart, not 0.4 s (README, "ETH/UCY"): the LocoVal scores its
        # predictions on the real time axis (true fps 25 / 6), continued at constant velocity to 4.8 s
        local true_fps=0
        [ "$scene" = eth ] && true_fps=4.1666667
        $PY evaluate.py metrics --predictions "$out/pred.npz" --locoval checkpoints/locoval_traj_vel.pt \
            --lambdas "[0.75, 0.8, 0.85, 0.5, 0.4]" --true-fps "$true_fps" --figures "$out/figures" \
            --figure-lambda 0.5 --out "$out/metrics.json"
        names+=("$scene"); files+=("$out/metrics.json")
    done
    local IFS=,
    $PY evaluate.py table --metrics "[${files[*]}]" --names "[${names[*]}]" --out results/eth_ucy_zero_shot.md \
        --title "ETH/UCY test splits, 20-head trajectory-only predictor (alpha = 0), filtered zero-shot by the traj_vel LocoVal"
}

eth_ucy_emloco() {
    check_eth_ucy
    for scene in zara1 hotel; do
        $PY train_htp.py --config configs/htp_eth_ucy.yaml --data "$ETH_UCY/$scene" \
            --locoval checkpoints/locoval_traj_vel.pt --alphas "[0, $ALPHA]" --seeds "[0, 1, 2]" \
            --sweep-dir "out/tables/eth_ucy_emloco_$scene"
        cp "out/tables/eth_ucy_emloco_$scene/table.md" "results/eth_ucy_emloco_$scene.md"
    done
}

readme() {   # README.md: the text between <!-- table:NAME --> and <!-- /table:NAME --> = results/NAME.md
    $PY - <<'EOF'
import glob, os, re
text = open("README.md").read()
for path in sorted(glob.glob("results/*.md")) + ["checkpoints/locoval_report.md"]:
    name = os.path.splitext(os.path.basename(path))[0]
    start, end = f"<!-- table:{name} -->", f"<!-- /table:{name} -->"
    if start in text:
        body = open(path).read().strip()
        text = re.sub(re.escape(start) + ".*?" + re.escape(end), lambda m: f"{start}\n{body}\n{end}", text, flags=re.S)
open("README.md.tmp", "w").write(text)
os.replace("README.md.tmp", "README.md")
EOF
}

case "${1:-}" in
    demo) demo; readme ;;
    demo_ablations) demo_ablations; readme ;;
    eth_ucy_zero_shot) eth_ucy_zero_shot; readme ;;
    eth_ucy_emloco) eth_ucy_emloco; readme ;;
    eth_ucy) eth_ucy_zero_shot; eth_ucy_emloco; readme ;;
    all) demo; demo_ablations; eth_ucy_zero_shot; eth_ucy_emloco; readme ;;
    readme) readme ;;
    *) echo "usage: bash run_tables.sh {demo|demo_ablations|eth_ucy_zero_shot|eth_ucy_emloco|eth_ucy|all|readme}"; exit 2 ;;
esac
