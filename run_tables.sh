#!/usr/bin/env bash
# The README's result tables, each from its own command. Runs and their outputs go to out/tables/;
# the final tables to $RESULTS (default out/results/, so that no run changes a tracked file;
# RESULTS=results writes the committed copies and splices them into README.md).
#   bash run_tables.sh humanoid   the committed humanoid on the four test case files (generated paths,
#                                 the ETH/UCY test recordings, standing, x4 speed): success, falls, error (~5 min)
#   bash run_tables.sh humanoid_val   the recipe's humanoid (RECIPE_HUMANOID, default out/humanoid/locomotion.pt:
#                                 train_locomotion.py --recipe configs/locomotion_recipe.yaml) beside the committed
#                                 one on the validation case files (the val recordings, generated, standing) (~6 min)
#   bash run_tables.sh demo       EmLoco vs alpha = 0 on the demo data (K = 1 and K = 20; alpha 0.1 and 1), 3 seeds;
#                                 the K = 20 heads' speed and motion primitives (demo_k20_motion.md)
#   bash run_tables.sh demo_bound   the Bayes lower bound of the demo's K = 1 error beside the K = 1 sweep,
#                                 and which of the two the pose LocoVal scores higher (needs `demo` first; ~30 s)
#   bash run_tables.sh figures    the README's demo figures from the committed predictor (after run_all.sh)
#   bash run_tables.sh eth_ucy_zero_shot   zero-shot LocoVal filter of a 20-head predictor per
#                                 leave-one-out split (alpha = 0, trained to early stopping), the paper's
#                                 rule and ours (median) at lambda_ 0.75-0.85, judged by the traj_vel LocoVal and by
#                                 our velocity-aware one (eth_ucy_zero_shot_velocity.md); LOCOVALS / TAG as below
#   bash run_tables.sh eth_ucy_emloco      EmLoco against the converged baseline (eth_ucy_zero_shot's predictors
#                                 are its alpha = 0) on the five splits, 20 heads, seeds SEEDS; alpha chosen per
#                                 scene on its validation split (seed 0 of ALPHA_GRID): one table of displacement,
#                                 head speed and motion-primitive chi-square (eth_ucy_emloco.md, and judged by our
#                                 velocity-aware LocoVal: eth_ucy_emloco_velocity.md) (30 trainings of 4-20 min each);
#                                 LOCOVALS=DIR TAG=_x: the same against DIR/locoval_traj_vel.pt into
#                                 out/tables/eth_ucy_emloco_x_<scene> (an experiment: tables in out/tables/);
#                                 MIN_SPEED=v: L_E only on samples observed at >= v m/s (train_htp.py);
#                                 EXTRA_ALPHA=a: alpha = a also at SEEDS beside the chosen alpha (default none)
#   bash run_tables.sh eth_ucy    both ETH/UCY tables
#   bash run_tables.sh eth_ucy_bf16   eth_ucy_zero_shot's predictors retrained faster (configs/htp_eth_ucy_bf16.yaml:
#                                 bf16, batch 512) beside them, seeds SEEDS: displacement, motion, epochs, time
#   bash run_tables.sh cmu        AMASS-style mocap (seed B.1 / Table 8) on the CMU clips: 30 fps,
#                                 12 + 30 frames, 20 heads, EmLoco vs alpha = 0 with the filter, 3 seeds
#   bash run_tables.sh benchmarks   benchmarks/bench_*.py, side by side in one run (~5 min)
#   bash run_tables.sh readme     splice $RESULTS/*.md into README.md (RESULTS=results) or out/README.md
#   bash run_tables.sh all        every final table above
# Experiments (docs/experiments.md; their tables go to out/tables/<name>.md, never to results/):
#   demo_small    the K = 1 sweep trained on the windows of PEOPLE (default 6 and 12) of the 36 train-split
#                 people drawn with each of DRAWS (default 0), 2160 / n epochs (~45 min per n and draw)
#   demo_long     the K = 1 sweep of `demo` trained for EPOCHS (default 180) instead of 60 (~9 min per run)
#   demo_grid     the K = 1 sweep over alpha 0, 0.03, 0.1, 0.3, 1, 3 at each of LRS (default 1e-4 1e-3)
#   demo_ablations  meanMSE vs minMSE (K = 20) and momentary observation (2 frames)
#   demo_exploit  K = 20 demo predictors trained against the committed, the jagged-path and the
#                 hard-negative LocoVals: head speed and motion-primitive chi-square (~1.5 h for ROUNDS=2)
#   eth_ucy_ensemble  zara1 / hotel EmLoco predictors trained against a mean of five LocoVals (~1 h)
#   eth_ucy_velocity  zara1 EmLoco (seed 0) against the seed's and our velocity-aware traj_vel LocoVal: do the
#                 heads still run fast and jitter? (validation split; ~20 min)
#   eth_ucy_judge  the humanoid itself as the filter's judge: the heads of eth_ucy_zero_shot's seed-0 predictors
#                 on 100 validation windows per split, rolled out; the filter and head ordering by their measured
#                 plausibility (the seed's label and ours) beside the two LocoVals; and the heads of eth_ucy_emloco's
#                 seed-0 predictors at the chosen alpha, judged the same four ways (~35 min of rollouts)
# lambda_: the seed's 0.75 / 0.8 / 0.85 (and 0.5 / 0.4 on the demo, in the range its LocoVal's scores take).
# Every HTP run resumes (--resume true): a finished run is picked up as it is, so rerunning a table
# after a change retrains only what was deleted; an EmLoco run (alpha > 0) trained against another
# LocoVal than the one named stops with a message (delete it to retrain; alpha = 0 never reads it).
# The experiments' own LocoVals (out/locoval_jagged, _hard<r>, _ensemble) are trained only when missing.
# ETH/UCY is read from $ETH_UCY (default ../shared/data/eth_ucy). Needs the committed LocoVal
# checkpoints (checkpoints/locoval_*.pt) and, for demo, out/demo_poses_filtered.npz (run_all.sh).
set -euo pipefail
cd "$(dirname "$0")"
PY=${PYTHON:-python}
ETH_UCY=${ETH_UCY:-../shared/data/eth_ucy}
CMU_MOCAP=${CMU_MOCAP:-../shared/data/cmu_mocap}
RESULTS=${RESULTS:-out/results}         # where the final tables go (results = the committed copies)
ALPHA=${ALPHA:-1}                       # the chosen EmLoco weight (see results/demo_alpha.md)
ROUNDS=${ROUNDS:-4}                     # demo_exploit: hard-negative rounds
JUDGES=("" _velocity)                   # ETH/UCY: the traj_vel LocoVals that score (locoval_traj_vel<judge>.pt):
                                        # the seed's label and ours (velocity-aware, docs/experiments.md V8)
SEEDS=${SEEDS:-0 1 2}                   # eth_ucy_zero_shot / _emloco: the seeds trained (one predictor per seed and split)
SCENES=${SCENES:-eth hotel univ zara1 zara2}   # eth_ucy_emloco: the leave-one-out splits run
LOCOVALS=${LOCOVALS:-checkpoints}       # eth_ucy_zero_shot / _emloco: the folder of the traj_vel LocoVal to train against ...
TAG=${TAG:-}                            # ... and a suffix of its run folders and results files (an experiment)
MIN_SPEED=${MIN_SPEED:-0}               # eth_ucy_emloco: train_htp.py --emloco-min-speed (0 = the seed's loss)
EXTRA_ALPHA=${EXTRA_ALPHA:-}           # eth_ucy_emloco: an alpha also run at SEEDS beside the chosen one (empty: none)
PEOPLE=${PEOPLE:-6 12}                  # demo_small: the numbers of train-split people ...
DRAWS=${DRAWS:-0}                       # ... and the seeds that draw them
EPOCHS=${EPOCHS:-180}                   # demo_long: the epochs of its K = 1 sweep
LRS=${LRS:-1e-4 1e-3}                   # demo_grid: the learning rates of its sweeps
RECIPE_HUMANOID=${RECIPE_HUMANOID:-out/humanoid/locomotion.pt}   # humanoid_val: the recipe's humanoid
ALPHA_GRID="0.03, 0.1, 0.3, 1"          # eth_ucy_emloco: the alphas whose seed-0 runs choose the alpha per split
SWEEP="[0, 0.1, $ALPHA]"                # demo / cmu: alpha = 0, 0.1 (the demo K = 1 validation's choice) and $ALPHA
mkdir -p out/tables "$RESULTS"

results_dir() {   # an experiment (TAG set) keeps its tables in out/tables/
    if [ -n "$TAG" ]; then echo out/tables; else echo "$RESULTS"; fi
}

humanoid() {   # the humanoid's table: the four test case files of checkpoints/README.md (real futures:
               # the test recordings of common/cases.py RECORDING_ROLES, per recording too)
    local d=out/tables/humanoid files=() c
    mkdir -p $d
    $PY evaluate.py cases --source generator --n 200 --seed 101 --out $d/cases_generator.npz
    $PY evaluate.py cases --source eth_ucy --data "$ETH_UCY" --role test --max-per-scene 150 --seed 102 --out $d/cases_eth_ucy_test.npz
    $PY evaluate.py cases --source generator --n 100 --speed-min 0 --speed-max 0.2 --seed 103 --out $d/cases_standing.npz
    $PY evaluate.py cases --source generator --n 100 --seed 104 --scale 4 --out $d/cases_fast4x.npz
    for c in generator eth_ucy_test standing fast4x; do
        local film=-1
        case $c in generator|standing) film=0 ;; esac     # films of case 0: a generated path, a stander
        $PY evaluate.py locomotion --checkpoint checkpoints/locomotion.pt --cases $d/cases_$c.npz --out $d/loco_$c.npz --film $film
        files+=("$d/loco_$c.npz.summary.json")
    done
    mkdir -p "$RESULTS/figures"
    cp $d/loco_generator.npz.film.png "$RESULTS/figures/humanoid_generator_film.png"
    cp $d/loco_standing.npz.film.png "$RESULTS/figures/humanoid_standing_film.png"
    $PY evaluate.py table --kind locomotion --row-label "case file" --mean false --metrics "[$(IFS=,; echo "${files[*]}")]" \
        --names "[generated paths 0.3-2 m/s, ETH/UCY test recordings, standing (< 0.2 m/s), x4 speed]" \
        --out "$RESULTS/humanoid.md" --title "checkpoints/locomotion.pt, 4.8 s rollouts (success: no fall and mean error <= 0.3 m)"
}

humanoid_val() {   # validation case files (the val recordings of RECORDING_ROLES, generated paths, standing):
                   # what a recipe is chosen on; the committed humanoid beside the recipe's
    local d=out/tables/humanoid_val files=() names=() c h
    mkdir -p $d
    $PY evaluate.py cases --source generator --n 200 --seed 201 --out $d/cases_generator.npz
    $PY evaluate.py cases --source eth_ucy --data "$ETH_UCY" --role val --max-per-scene 100 --seed 7 --out $d/cases_eth_ucy_val.npz
    $PY evaluate.py cases --source generator --n 100 --speed-min 0 --speed-max 0.2 --seed 203 --out $d/cases_standing.npz
    for h in checkpoints/locomotion.pt "$RECIPE_HUMANOID"; do
        local tag; tag=$(basename "$(dirname "$h")")
        for c in generator eth_ucy_val standing; do
            $PY evaluate.py locomotion --checkpoint "$h" --cases $d/cases_$c.npz --out $d/loco_${tag}_$c.npz --film -1
            files+=("$d/loco_${tag}_$c.npz.summary.json")
        done
        names+=("$h — generated paths 0.3-2 m/s" "$h — ETH/UCY val recordings" "$h — standing (< 0.2 m/s)")
    done
    local IFS=,
    $PY evaluate.py table --kind locomotion --row-label "humanoid: case file" --mean false --metrics "[${files[*]}]" \
        --names "[${names[*]}]" --out "$RESULTS/humanoid_val.md" \
        --title "Validation case files, 4.8 s rollouts (success: no fall and mean error <= 0.3 m)"
}

figures() {   # the README's demo figures, from the committed K = 20 EmLoco predictor (evaluate.py metrics --figures)
    need_demo_data
    local d=out/tables/figures
    $PY evaluate.py htp --checkpoint checkpoints/htp_demo_emloco.pt --out $d/demo_pred_emloco.npz
    $PY evaluate.py metrics --predictions $d/demo_pred_emloco.npz --locoval checkpoints/locoval_traj_vel_pose.pt \
        --lambdas "[0.4]" --figures $d/demo_emloco --figure-lambda 0.4 --out $d/demo_metrics_emloco.json
    mkdir -p "$RESULTS/figures"
    cp $d/demo_emloco/samples.png "$RESULTS/figures/demo_emloco_samples.png"
}

benchmarks() {   # each benchmark measures its settings side by side in one run
    need_demo_data
    { $PY benchmarks/bench_htp.py; echo; $PY benchmarks/bench_locoval.py; echo; $PY benchmarks/bench_locomotion.py; } \
        | grep -v "^b3Warning\|^urdfdom" > out/tables/benchmarks.md       # PyBullet's URDF notes go to stdout
    cp out/tables/benchmarks.md "$RESULTS/benchmarks.md"
}

need_demo_data() {
    [ -f out/demo_poses_filtered.npz ] || { echo "run_tables: run bash run_all.sh first (out/demo_poses_filtered.npz)"; exit 1; }
}

demo() {
    need_demo_data
    $PY train_htp.py --config configs/htp_demo.yaml --alphas "$SWEEP" --seeds "[0, 1, 2]" \
        --sweep-dir out/tables/demo_k1 --resume true
    cp out/tables/demo_k1/table.md "$RESULTS/demo_alpha.md"
    $PY train_htp.py --config configs/htp_demo.yaml --heads 20 --alphas "$SWEEP" --seeds "[0, 1, 2]" \
        --sweep-dir out/tables/demo_k20 --resume true
    cp out/tables/demo_k20/table.md "$RESULTS/demo_k20.md"
    # head speed and motion primitives of the K = 20 heads (do they exploit the LocoVal?)
    motion_tables "$RESULTS/demo_k20_motion.md" "Demo test split, K = 20, 60 epochs, seeds 0-2; mean score by the %s LocoVal" \
        "pose:checkpoints/locoval_traj_vel_pose.pt" "alpha = 0:out/tables/demo_k20/alpha0_seed{seed}" \
        "alpha = 0.1:out/tables/demo_k20/alpha0.1_seed{seed}" "alpha = $ALPHA:out/tables/demo_k20/alpha${ALPHA}_seed{seed}"
}

demo_bound() {
    [ -f out/tables/demo_k1/table.json ] || { echo "run_tables: run bash run_tables.sh demo first"; exit 1; }
    mkdir -p "$RESULTS/figures"
    $PY demo/bayes_bound.py --sweep-dir out/tables/demo_k1 --out "$RESULTS/demo_bound.md" \
        --figure "$RESULTS/figures/demo_bound.png"
}

demo_small() {
    need_demo_data
    for n in $PEOPLE; do for d in $DRAWS; do
        $PY train_htp.py --config configs/htp_demo.yaml --train-people "$n" --train-people-seed "$d" \
            --epochs $((2160 / n)) --alphas "$SWEEP" --seeds "[0, 1, 2]" \
            --sweep-dir "out/tables/demo_small${n}_draw$d" --resume true
        cp "out/tables/demo_small${n}_draw$d/table.md" "out/tables/demo_small${n}_draw$d.md"
    done; done
}

demo_long() {
    need_demo_data
    $PY train_htp.py --config configs/htp_demo.yaml --epochs "$EPOCHS" --alphas "$SWEEP" --seeds "[0, 1, 2]" \
        --sweep-dir "out/tables/demo_long$EPOCHS" --resume true
    cp "out/tables/demo_long$EPOCHS/table.md" "out/tables/demo_long$EPOCHS.md"
}

demo_grid() {
    need_demo_data
    for lr in $LRS; do
        $PY train_htp.py --config configs/htp_demo.yaml --lr "$lr" --alphas "[0, 0.03, 0.1, 0.3, 1, 3]" \
            --seeds "[0, 1, 2]" --sweep-dir "out/tables/demo_grid_lr$lr" --resume true
        cp "out/tables/demo_grid_lr$lr/table.md" "out/tables/demo_grid_lr$lr.md"
    done
}

demo_ablations() {
    need_demo_data
    $PY train_htp.py --config configs/htp_demo.yaml --heads 20 --loss mean --alphas "[0, $ALPHA]" \
        --seeds "[0, 1, 2]" --sweep-dir out/tables/demo_k20_meanmse --resume true
    cp out/tables/demo_k20_meanmse/table.md out/tables/demo_k20_meanmse.md
    $PY train_htp.py --config configs/htp_demo.yaml --obs-frames 2 --alphas "[0, $ALPHA]" --seeds "[0, 1, 2]" \
        --sweep-dir out/tables/demo_momentary --resume true
    cp out/tables/demo_momentary/table.md out/tables/demo_momentary.md
}

# motion_tables OUT TITLE "LABEL:LOCOVAL ..." "NAME:BASE" ...: the test predictions of each run
# (checkpoints BASE.pt, {seed} in BASE replaced by 0, 1, 2) scored by each LocoVal; one motion table per
# LocoVal (head speed, motion-primitive chi-square, mean score), written to OUT with %s replaced by its LABEL
motion_tables() {
    local out=$1 title=$2 judges=$3 names=() bases=() run seed base judge
    shift 3
    for run in "$@"; do
        for seed in 0 1 2; do
            base="${run#*:}"
            base=${base//"{seed}"/$seed}
            $PY evaluate.py htp --checkpoint "$base.pt" --out "$base.pred.npz"
            for judge in $judges; do
                $PY evaluate.py metrics --predictions "$base.pred.npz" --locoval "${judge#*:}" --out "$base.metrics_${judge%%:*}.json"
            done
            names+=("${run%%:*}"); bases+=("$base")
        done
    done
    for judge in $judges; do
        local files=() label=${judge%%:*}
        for base in "${bases[@]}"; do files+=("$base.metrics_$label.json"); done
        $PY evaluate.py table --kind motion --row-label predictor --mean false --metrics "[$(IFS=,; echo "${files[*]}")]" \
            --names "[$(IFS=,; echo "${names[*]}")]" --out "${out//%s/$label}" --title "${title//%s/$label}"
    done
}

demo_exploit() {
    [ -f "out/tables/demo_k20/alpha${ALPHA}_seed0.pt" ] || { echo "run_tables: run bash run_tables.sh demo first"; exit 1; }
    [ -f out/locoval_jagged/locoval_traj_vel_pose.pt ] ||
        $PY train_locoval.py --config configs/train_locoval_jagged.yaml       # + 20 % jagged paths
    $PY train_htp.py --config configs/htp_demo.yaml --heads 20 --alphas "[$ALPHA]" --seeds "[0, 1, 2]" \
        --locoval out/locoval_jagged/locoval_traj_vel_pose.pt --sweep-dir out/exp_jagged_k20 --resume true
    # hard-negative loop: each round labels the last EmLoco predictor's own train-split heads
    # (seed 0, 3,000 heads) by rollouts, adds them to the LocoVal's pairs and retrains both
    local prev=out/exp_jagged_k20 cases=() r
    mkdir -p out/exp_hard
    for r in $(seq 1 "$ROUNDS"); do
        $PY evaluate.py htp --checkpoint "$prev/alpha${ALPHA}_seed0.pt" --split train --out "out/exp_hard/pred_train_r$r.npz"
        $PY evaluate.py cases --source predictions --data "out/exp_hard/pred_train_r$r.npz" --n 3000 --seed $((4 + r)) \
            --out "out/exp_hard/hard_r$r.npz"
        cases+=("out/exp_hard/hard_r$r.npz")
        [ -f "out/locoval_hard$r/locoval_traj_vel_pose.pt" ] ||
            $PY train_locoval.py --config configs/train_locoval_hard.yaml --hard-cases "[$(IFS=,; echo "${cases[*]}")]" \
                --out-dir "out/locoval_hard$r"
        $PY train_htp.py --config configs/htp_demo.yaml --heads 20 --alphas "[$ALPHA]" --seeds "[0, 1, 2]" \
            --locoval "out/locoval_hard$r/locoval_traj_vel_pose.pt" --sweep-dir "out/exp_hard${r}_k20" --resume true
        prev="out/exp_hard${r}_k20"
    done
    local last="hard$ROUNDS" runs=("alpha = 0:out/tables/demo_k20/alpha0_seed{seed}"
        "alpha = $ALPHA (committed LocoVal):out/tables/demo_k20/alpha${ALPHA}_seed{seed}"
        "alpha = $ALPHA (jagged-path LocoVal):out/exp_jagged_k20/alpha${ALPHA}_seed{seed}")
    for r in $(seq 1 "$ROUNDS"); do runs+=("alpha = $ALPHA (hard negatives round $r):out/exp_hard${r}_k20/alpha${ALPHA}_seed{seed}"); done
    motion_tables "out/tables/demo_exploit_%s.md" \
        "Demo test split, K = 20, 60 epochs, seeds 0-2; mean LocoVal score by the %s pose LocoVal" \
        "committed:checkpoints/locoval_traj_vel_pose.pt $last:out/locoval_$last/locoval_traj_vel_pose.pt" "${runs[@]}"
    { cat out/tables/demo_exploit_committed.md; echo; echo "The same predictors scored by the last (round $ROUNDS) hard-negative LocoVal:"; echo;
      grep '^|' "out/tables/demo_exploit_$last.md"; } > out/tables/demo_exploit.md
}

check_eth_ucy() {
    [ -d "$ETH_UCY" ] || { echo "run_tables: ETH/UCY not found at $ETH_UCY (set ETH_UCY=...)"; exit 1; }
}

# score_eth_ucy CKPT SCENE PRED PREFIX FIGURES: CKPT's test predictions (PRED), judged by each LocoVal of JUDGES
# that $LOCOVALS has: PREFIX<judge>$TAG.json,
# the paper's rule and ours (median) at lambda_ 0.75-0.85; the first judge's figures in FIGURES ('' = none).
# Without FIGURES, a file already made from the same inputs and newer than them is kept (delete it to rescore)
score_eth_ucy() {
    local ckpt=$1 scene=$2 pred=$3 prefix=$4 figures=() judge lv true_fps=0 keep=true
    [ -n "$5" ] && figures=(--figures "$5" --figure-lambda 0.5) && keep=false
    # eth: its rows are 0.24 s apart, not 0.4 s (README, "ETH/UCY"): the LocoVal scores its
    # predictions on the real time axis (true fps 25 / 6), continued at constant velocity to 4.8 s
    [ "$scene" = eth ] && true_fps=4.1666667
    $keep && up_to_date "$pred" "checkpoint: $ckpt" "$ckpt" || $PY evaluate.py htp --checkpoint "$ckpt" --out "$pred"
    for judge in "${JUDGES[@]}"; do
        lv="$LOCOVALS/locoval_traj_vel$judge.pt"
        [ -f "$lv" ] || continue
        $keep && up_to_date "$prefix$judge$TAG.json" "locoval: $lv" "$pred" "$lv" ||
            $PY evaluate.py metrics --predictions "$pred" --locoval "$lv" --lambdas "[0.75, 0.8, 0.85]" \
                --filter-rule median --true-fps "$true_fps" "${figures[@]}" --out "$prefix$judge$TAG.json"
        figures=()                                     # the figures of the first judge only
    done
}

up_to_date() {   # up_to_date FILE LINE INPUT...: FILE was made with LINE in its .config.yaml and is newer than every INPUT
    local f=$1 line=$2 i
    shift 2
    [ -f "$f" ] && grep -qxF "$line" "$f.config.yaml" 2>/dev/null || return 1
    for i in "$@"; do [ -f "$i" ] && [ "$f" -nt "$i" ] || return 1; done
}

eth_ucy_zero_shot() {
    check_eth_ucy
    local names=() files=() judge
    for scene in eth hotel univ zara1 zara2; do
        for seed in $SEEDS; do
            local out=out/tables/eth_ucy/$scene/seed$seed
            mkdir -p "$out"
            $PY train_htp.py --config configs/htp_eth_ucy.yaml --data "$ETH_UCY/$scene" --seed "$seed" \
                --out "$out/htp.pt" --resume true
            local figures=""
            [ "$seed" = 0 ] && figures="$out/figures$TAG"
            score_eth_ucy "$out/htp.pt" "$scene" "$out/pred.npz" "$out/metrics" "$figures"
        done
    done
    # the tables (one per LocoVal): every scene with all seeds of SEEDS_TABLE (default: SEEDS), mean +- std over seeds
    local label
    for judge in "${JUDGES[@]}"; do
        [ -f "$LOCOVALS/locoval_traj_vel$judge.pt" ] || continue
        names=(); files=(); label="the traj_vel LocoVal ($LOCOVALS)"
        [ -n "$judge" ] && label="our velocity-aware traj_vel LocoVal ($LOCOVALS/locoval_traj_vel_velocity.pt)"
        for scene in eth hotel univ zara1 zara2; do
            for seed in ${SEEDS_TABLE:-$SEEDS}; do
                names+=("$scene"); files+=("out/tables/eth_ucy/$scene/seed$seed/metrics$judge$TAG.json")
            done
        done
        local f missing=""
        for f in "${files[@]}"; do [ -f "$f" ] || missing=$f; done
        if [ -n "$missing" ]; then echo "run_tables: no $missing (rerun with its seed in SEEDS): table$judge skipped"; continue; fi
        (IFS=,; $PY evaluate.py table --metrics "[${files[*]}]" --names "[${names[*]}]" --out "$(results_dir)/eth_ucy_zero_shot$judge$TAG.md" \
            --title "ETH/UCY test splits, 20-head trajectory-only predictor (alpha = 0; configs/htp_eth_ucy.yaml: to early stopping), filtered zero-shot by $label with the paper's rule and ours (median); seeds ${SEEDS_TABLE:-$SEEDS}")
    done
    if [ -z "$TAG" ]; then     # the README's figure: ADE of the heads per LocoVal score bin, zara1 seed 0
        mkdir -p "$RESULTS/figures"
        cp out/tables/eth_ucy/zara1/seed0/figures/ade_by_score.png "$RESULTS/figures/eth_ucy_zara1_ade_by_score.png"
    fi
}

need_baseline() {   # need_baseline SCENE...: eth_ucy_zero_shot's predictors (alpha = 0) of SEEDS on each SCENE
    local scene seed
    for scene in "$@"; do
        for seed in $SEEDS; do
            [ -f "out/tables/eth_ucy/$scene/seed$seed/htp.pt" ] ||
                { echo "run_tables: no out/tables/eth_ucy/$scene/seed$seed/htp.pt: run bash run_tables.sh eth_ucy_zero_shot first (alpha = 0)"; exit 1; }
        done
    done
}

chosen_alpha() {   # chosen_alpha DIR: the alpha of ALPHA_GRID whose seed-0 run in DIR has the lowest validation metric
    $PY -c 'import sys; from common.io import load_torch
grid = [float(a) for a in sys.argv[2].split(",")]
val = {a: load_torch("%s/alpha%g_seed0.pt" % (sys.argv[1], a))["best_val"] for a in grid}
print("%g" % min(grid, key=val.get))' "$1" "$ALPHA_GRID"
}

eth_ucy_emloco() {   # EmLoco against the converged baseline: its alpha = 0 rows are eth_ucy_zero_shot's predictors
    check_eth_ucy
    local scene seed judge names=() chosen_by="" base=() seeds
    seeds="[$(echo $SEEDS | sed 's/ /, /g')]"
    need_baseline $SCENES
    for scene in $SCENES; do
        local dir="out/tables/eth_ucy_emloco${TAG}_$scene" chosen alphas a
        # alpha chosen on the validation split: seed 0 of ALPHA_GRID (out/tables/eth_ucy_alpha${TAG}_<scene>.md),
        # the one of lowest validation minADE; then SEEDS of it and of $EXTRA_ALPHA
        $PY train_htp.py --config configs/htp_eth_ucy.yaml --data "$ETH_UCY/$scene" \
            --locoval "$LOCOVALS/locoval_traj_vel.pt" --alphas "[$ALPHA_GRID]" --seeds "[0]" \
            --emloco-min-speed "$MIN_SPEED" --sweep-dir "$dir" --resume true
        cp "$dir/table.md" "out/tables/eth_ucy_alpha${TAG}_$scene.md"
        chosen=$(chosen_alpha "$dir")
        echo "run_tables: $scene: alpha = $chosen chosen on validation"
        chosen_by="$chosen_by${chosen_by:+, }$scene $chosen"
        alphas=$chosen
        [ -n "$EXTRA_ALPHA" ] && [ "$chosen" != "$EXTRA_ALPHA" ] && alphas="$alphas, $EXTRA_ALPHA"
        $PY train_htp.py --config configs/htp_eth_ucy.yaml --data "$ETH_UCY/$scene" \
            --locoval "$LOCOVALS/locoval_traj_vel.pt" --alphas "[$alphas]" --seeds "$seeds" \
            --emloco-min-speed "$MIN_SPEED" --sweep-dir "$dir" --resume true
        for seed in $SEEDS; do
            local zero="out/tables/eth_ucy/$scene/seed$seed"
            score_eth_ucy "$zero/htp.pt" "$scene" "$zero/pred.npz" "$zero/metrics" ""
            names+=("'$scene: alpha = 0'"); base+=("$zero/metrics")
            for a in $chosen $EXTRA_ALPHA; do       # (an EXTRA_ALPHA that is the chosen one: the same runs twice)
                local run="$dir/alpha${a}_seed$seed"
                score_eth_ucy "$run.pt" "$scene" "$run.pred.npz" "$run.metrics" ""
                base+=("$run.metrics")
            done
            names+=("'$scene: alpha chosen on validation'")
            [ -n "$EXTRA_ALPHA" ] && names+=("'$scene: alpha = $EXTRA_ALPHA'")
        done
    done
    # one table per judge: per scene and, averaged over the scenes per seed, per predictor (mean ± std over seeds)
    for judge in "${JUDGES[@]}"; do
        [ -f "$LOCOVALS/locoval_traj_vel$judge.pt" ] || continue
        local files=() label="the LocoVal trained against" b
        [ -n "$judge" ] && label="our velocity-aware traj_vel LocoVal (not trained against)"
        for b in "${base[@]}"; do files+=("$b$judge$TAG.json"); done
        (IFS=,; $PY evaluate.py table --kind motion --row-label "scene: predictor" --metrics "[${files[*]}]" --names "[${names[*]}]" \
            --out "$(results_dir)/eth_ucy_emloco$judge$TAG.md" \
            --title "ETH/UCY test splits, K = 20, trained to early stopping (configs/htp_eth_ucy.yaml), seeds $SEEDS; EmLoco against $LOCOVALS/locoval_traj_vel.pt, alpha chosen on validation ($chosen_by); mean score by $label")
    done
}

eth_ucy_bf16() {   # issue 34 item 1: the baseline trained faster (configs/htp_eth_ucy_bf16.yaml) beside it
    check_eth_ucy
    local scene seed names=() files=() runs=()
    need_baseline eth hotel univ zara1 zara2
    for scene in eth hotel univ zara1 zara2; do
        for seed in $SEEDS; do
            local zero=out/tables/eth_ucy/$scene/seed$seed out=out/tables/eth_ucy_bf16/$scene/seed$seed
            mkdir -p "$out"
            $PY train_htp.py --config configs/htp_eth_ucy_bf16.yaml --data "$ETH_UCY/$scene" --seed "$seed" \
                --out "$out/htp.pt" --resume true
            score_eth_ucy "$zero/htp.pt" "$scene" "$zero/pred.npz" "$zero/metrics" ""
            score_eth_ucy "$out/htp.pt" "$scene" "$out/pred.npz" "$out/metrics" ""
            names+=("'$scene: fp32, batch 128'" "'$scene: bf16, batch 512'")
            files+=("$zero/metrics$TAG.json" "$out/metrics$TAG.json"); runs+=("$scene:fp32, batch 128:$zero" "$scene:bf16, batch 512:$out")
        done
    done
    local table="$(results_dir)/eth_ucy_bf16.md"
    (IFS=,; $PY evaluate.py table --kind motion --row-label "scene: training" --metrics "[${files[*]}]" --names "[${names[*]}]" \
        --out "$table" --title "ETH/UCY test splits, K = 20, trained to early stopping, seeds $SEEDS: configs/htp_eth_ucy.yaml (fp32, batch 128, lr 5e-4) and configs/htp_eth_ucy_bf16.yaml (bf16, batch 512, lr 1e-3); mean score by $LOCOVALS/locoval_traj_vel.pt")
    # the runs' epochs and training time, from their CSVs (<out>.csv: one row per epoch, its seconds); the
    # times are those of however the runs were run (the committed ones: two single-thread processes side by side)
    $PY - "$table" "${runs[@]}" <<'EOF'
import csv, sys
import numpy as np
table, runs = sys.argv[1], [r.split(":", 2) for r in sys.argv[2:]]
got = {}
for scene, name, d in runs:
    rows = list(csv.DictReader(open(f"{d}/htp.pt.csv")))
    got.setdefault((scene, name), []).append((len(rows), sum(float(r["seconds"]) for r in rows) / 60))
lines = ["", "Epochs (to early stopping) and training time per run, from each run's CSV (mean ± std over seeds; "
         "times as the runs were run):", "",
         "| scene: training | epochs | training time [min] |", "| --- | --- | --- |"]
for (scene, name), v in got.items():
    e, t = np.array(v).T
    lines.append(f"| {scene}: {name} | {e.mean():.1f} ± {e.std():.1f} | {t.mean():.1f} ± {t.std():.1f} |")
for name in dict.fromkeys(n for _, n, _ in runs):
    t = [np.mean([x[1] for x in v]) for (s, n), v in got.items() if n == name]
    lines.append(f"| the five splits, one run each: {name} | | {np.sum(t):.1f} |")
open(table, "a").write("\n".join(lines) + "\n")
EOF
}

eth_ucy_ensemble() {   # experiment: EmLoco against a mean of five LocoVals (after eth_ucy_emloco)
    check_eth_ucy
    local scene
    for scene in zara1 hotel; do
        [ -f "out/tables/eth_ucy_emloco_$scene/alpha${ALPHA}_seed2.pt" ] || { echo "run_tables: run EXTRA_ALPHA=$ALPHA SCENES=\"zara1 hotel\" bash run_tables.sh eth_ucy_emloco first"; exit 1; }
    done
    [ -f out/locoval_ensemble/locoval_traj_vel.pt ] || $PY train_locoval.py --config configs/train_locoval_ensemble.yaml
    for scene in zara1 hotel; do
        local ref="out/tables/eth_ucy_emloco_$scene" dir="out/tables/eth_ucy_ensemble_$scene"
        $PY train_htp.py --config configs/htp_eth_ucy.yaml --data "$ETH_UCY/$scene" \
            --locoval out/locoval_ensemble/locoval_traj_vel.pt --alphas "[$ALPHA]" --seeds "[0, 1, 2]" \
            --sweep-dir "$dir" --resume true
        motion_tables "out/tables/eth_ucy_ensemble_${scene}_%s.md" \
            "$scene test split, K = 20, to early stopping, seeds 0-2; mean score by the %s traj_vel LocoVal" \
            "committed:checkpoints/locoval_traj_vel.pt ensemble:out/locoval_ensemble/locoval_traj_vel.pt" \
            "alpha = 0:out/tables/eth_ucy/$scene/seed{seed}/htp" "alpha = $ALPHA (committed LocoVal):$ref/alpha${ALPHA}_seed{seed}" \
            "alpha = $ALPHA (ensemble of 5 LocoVals):$dir/alpha${ALPHA}_seed{seed}"
    done
}

eth_ucy_velocity() {   # experiment (docs/experiments.md V9): zara1, seed 0, EmLoco against the seed's traj_vel
                       # LocoVal and against ours (velocity-aware label); validation-split heads: speed, χ² (~20 min)
    check_eth_ucy
    local d=out/exp_vel_zara1 names=() files=() lv a judge
    lv_file() { if [ "$1" = velocity ]; then echo checkpoints/locoval_traj_vel_velocity.pt; else echo checkpoints/locoval_traj_vel.pt; fi; }
    mkdir -p $d
    $PY train_htp.py --config configs/htp_eth_ucy.yaml --data "$ETH_UCY/zara1" --seed 0 --out $d/alpha0.pt --resume true
    $PY evaluate.py htp --checkpoint $d/alpha0.pt --split val --out $d/alpha0.val.npz
    local runs=(alpha0)
    for lv in traj_vel velocity; do
        for a in 0.1 1; do
            $PY train_htp.py --config configs/htp_eth_ucy.yaml --data "$ETH_UCY/zara1" --seed 0 --alpha $a \
                --locoval "$(lv_file $lv)" --out "$d/${lv}_alpha$a.pt" --resume true
            $PY evaluate.py htp --checkpoint "$d/${lv}_alpha$a.pt" --split val --out "$d/${lv}_alpha$a.val.npz"
            runs+=("${lv}_alpha$a")
        done
    done
    for judge in traj_vel velocity; do
        names=(); files=()
        for r in "${runs[@]}"; do
            $PY evaluate.py metrics --predictions "$d/$r.val.npz" --locoval "$(lv_file $judge)" \
                --lambdas "[0.8]" --out "$d/$r.val.$judge.json"
            names+=("$r"); files+=("$d/$r.val.$judge.json")
        done
        $PY evaluate.py table --kind motion --row-label predictor --mean false --metrics "[$(IFS=,; echo "${files[*]}")]" \
            --names "[$(IFS=,; echo "${names[*]}")]" --out "out/tables/eth_ucy_velocity_$judge.md" \
            --title "zara1 validation split, K = 20, to early stopping, seed 0; mean score by the $judge LocoVal"
    done
}

eth_ucy_judge() {   # experiment (docs/experiments.md E20): is a better LocoVal the way to a better filter? and are
                    # EmLoco's heads more plausible to the humanoid itself, or only to the LocoVal?
    check_eth_ucy
    local d=out/tables/eth_ucy_judge scene chosen chosen_by="" i names=() files=() motion_names=() motion_files=()
    local judges=(plausibility velocity_plausibility locoval locoval_velocity)
    local labels=("measured plausibility" "measured velocity_plausibility" "LocoVal traj_vel" "LocoVal traj_vel_velocity")
    SEEDS=0 need_baseline eth hotel univ zara1 zara2
    mkdir -p $d
    judge_heads() {   # judge_heads CHECKPOINT PREFIX: its heads on 100 validation windows, rolled out, judged four ways
        local judge
        if ! up_to_date $2.rollouts.npz "cases: $2.cases.npz" $1; then
            $PY evaluate.py htp --checkpoint $1 --split val --windows 100 --out $2.val.npz
            $PY evaluate.py cases --source predictions --data $2.val.npz --n 0 --out $2.cases.npz
            $PY evaluate.py locomotion --cases $2.cases.npz --out $2.rollouts.npz --film -1
        fi
        for judge in plausibility velocity_plausibility; do
            $PY evaluate.py metrics --predictions $2.val.npz --rollouts $2.rollouts.npz --rollout-label $judge \
                --filter-rule median --out $2.$judge.json
        done
        for judge in "${JUDGES[@]}"; do
            $PY evaluate.py metrics --predictions $2.val.npz --locoval checkpoints/locoval_traj_vel$judge.pt \
                --filter-rule median --out $2.locoval$judge.json
        done
    }
    for scene in eth hotel univ zara1 zara2; do
        judge_heads out/tables/eth_ucy/$scene/seed0/htp.pt $d/$scene
        for i in 0 1 2 3; do names+=("'$scene: ${labels[i]}'"); files+=("$d/$scene.${judges[i]}.json"); done
        # the EmLoco predictor (seed 0) at the alpha eth_ucy_emloco chose on validation, judged the same ways
        [ -f out/tables/eth_ucy_emloco_$scene/alpha0.03_seed0.pt ] || continue
        chosen=$(chosen_alpha out/tables/eth_ucy_emloco_$scene)
        chosen_by="$chosen_by${chosen_by:+, }$scene $chosen"
        judge_heads out/tables/eth_ucy_emloco_$scene/alpha${chosen}_seed0.pt $d/${scene}_alpha$chosen
        for i in 0 1 2 3; do
            motion_names+=("'$scene: alpha = 0, ${labels[i]}'" "'$scene: alpha chosen on validation, ${labels[i]}'")
            motion_files+=("$d/$scene.${judges[i]}.json" "$d/${scene}_alpha$chosen.${judges[i]}.json")
        done
    done
    $PY evaluate.py table --metrics "[$(IFS=,; echo "${files[*]}")]" --names "[$(IFS=,; echo "${names[*]}")]" \
        --out out/tables/eth_ucy_judge.md --title "ETH/UCY validation splits, 100 windows each, the 20 heads of the seed-0 \
baseline (configs/htp_eth_ucy.yaml) filtered by the humanoid's measured plausibility of every head (the seed's label and \
ours, velocity-aware) and by the LocoVals that learn them"
    if [ ${#motion_files[@]} -gt 0 ]; then
        $PY evaluate.py table --kind motion --row-label "scene: predictor, judge" \
            --metrics "[$(IFS=,; echo "${motion_files[*]}")]" --names "[$(IFS=,; echo "${motion_names[*]}")]" \
            --out out/tables/eth_ucy_judge_emloco.md --title "The same windows: the heads of the baseline and of the EmLoco \
predictor (seed 0; alpha chosen on validation: $chosen_by); the score column is each row's judge's mean score"
    fi
}

cmu() {
    [ -d "$CMU_MOCAP" ] || { echo "run_tables: CMU clips not found at $CMU_MOCAP (set CMU_MOCAP=...)"; exit 1; }
    # one clip held out for test, one for validation; the others train (only 07_01, 08_09 and one
    # window of 35_17 are long enough for a 1.4 s window; the 16_41 and 09_01 clips are not)
    $PY convert_poses.py --input "$CMU_MOCAP" --scene-splits "[16_27=test, 02_03=val]" --out out/cmu_poses.npz
    $PY train_htp.py --config configs/htp_cmu.yaml --alphas "$SWEEP" --seeds "[0, 1, 2]" --sweep-dir out/tables/cmu --resume true
    cp out/tables/cmu/table.md "$RESULTS/cmu_mocap.md"
}

readme() {   # the text between <!-- table:NAME --> and <!-- /table:NAME --> = $RESULTS/NAME.md
    local target=out/README.md
    [ "$RESULTS" = results ] && target=README.md
    RESULTS="$RESULTS" TARGET="$target" $PY - <<'EOF'
import glob, os, re
results, target = os.environ["RESULTS"], os.environ["TARGET"]
text = open("README.md").read()
for path in sorted(glob.glob(f"{results}/*.md")) + ["checkpoints/locoval_report.md", "checkpoints/locoval_pose_report.md"]:
    name = os.path.splitext(os.path.basename(path))[0]
    start, end = f"<!-- table:{name} -->", f"<!-- /table:{name} -->"
    if start in text:
        body = open(path).read().strip()
        text = re.sub(re.escape(start) + ".*?" + re.escape(end), lambda m: f"{start}\n{body}\n{end}", text, flags=re.S)
open(target + ".tmp", "w").write(text)
os.replace(target + ".tmp", target)
print(f"run_tables: the tables of {results}/ spliced into {target}")
EOF
}

case "${1:-}" in
    humanoid) humanoid; readme ;;
    humanoid_val) humanoid_val; readme ;;
    demo) demo; readme ;;
    demo_bound) demo_bound; readme ;;
    demo_small) demo_small ;;
    demo_long) demo_long ;;
    demo_grid) demo_grid ;;
    demo_ablations) demo_ablations ;;
    demo_exploit) demo_exploit ;;
    eth_ucy_zero_shot) eth_ucy_zero_shot; readme ;;
    eth_ucy_emloco) eth_ucy_emloco; readme ;;
    eth_ucy) eth_ucy_zero_shot; eth_ucy_emloco; readme ;;
    eth_ucy_bf16) eth_ucy_bf16 ;;
    eth_ucy_ensemble) eth_ucy_ensemble ;;
    eth_ucy_velocity) eth_ucy_velocity ;;
    eth_ucy_judge) eth_ucy_judge ;;
    cmu) cmu; readme ;;
    figures) figures ;;
    benchmarks) benchmarks; readme ;;
    all) humanoid; demo; demo_bound; figures; eth_ucy_zero_shot; eth_ucy_emloco; cmu; benchmarks; readme ;;
    readme) readme ;;
    *) echo "usage: bash run_tables.sh {humanoid|humanoid_val|demo|demo_bound|figures|eth_ucy_zero_shot|eth_ucy_emloco|eth_ucy|eth_ucy_bf16|cmu|benchmarks|all|readme|demo_small|demo_long|demo_grid|demo_ablations|demo_exploit|eth_ucy_ensemble|eth_ucy_velocity|eth_ucy_judge}"; exit 2 ;;
esac
