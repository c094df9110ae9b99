# Phase 7 (an experiment; see checkpoints/README.md): phase 5's run (then the committed
# checkpoint, now checkpoints/locomotion_v2.pt, written as out/exp_b.pt) continued with --resume true from its
# iteration 1557, one worker each, side by side:
#   A  python train_locomotion.py --config configs/train_locomotion_phase7.yaml --out out/phase7_a.pt --resume true
#   B  python train_locomotion.py --config configs/train_locomotion_phase7.yaml --out out/phase7_b.pt --resume true --speed-max 1.8
# (out/phase7_{a,b}.pt{,.resume.pt,.csv} start as copies of out/exp_b.pt's). Both train half of
# the episodes from evaluate.py's start of a case without a pose (p_case_start: the walk clip at
# START_PHASE, at the path's first-step velocity) and more slow episodes (p_slow 0.25: the
# standing cases the humanoid falls in); B also drops the generated paths faster than 1.8 m/s,
# which this walker cannot follow (it reaches ~1.15 m/s on a straight 1.5 m/s path).
out: out/phase7_a.pt
iterations: 3700
workers: 1
minibatch: 256
actor_lr: 1.0e-6
task_lr: 2.0e-5
noise_start: 0.005
noise_end: 0.005
critic_warmup: 0
w_vel: 0.3
speed_max: 2.5
init_clips: [humanoid3d_walk.txt, walker/0walk_forward.txt, walker/turn_left0.txt,
             walker/turn_left1.txt, walker/turn_right0.txt, walker/turn_right1.txt]
p_slow: 0.25
p_case_start: 0.5
real_paths: [demo/demo_tracks.npz, ../shared/data/eth_ucy/zara1/train/crowds_zara03_train.txt,
             ../shared/data/eth_ucy/zara1/train/uni_examples_train.txt]
p_real_paths: 0.25
