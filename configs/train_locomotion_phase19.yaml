# Phase 19 (see checkpoints/README.md): phase 17 with its slow skill trained on: phase 14
# (checkpoints/locomotion_v6.pt, phase 11's walk and stand skill, with the fast skill
# checkpoints/locomotion_fast_v1.pt for paths of mean speed >= 1.3 m/s) plus the slow skill of phase 18
# B at iteration 300 (phase 16 A's iteration 161 trained on steady slow paths with 15 % stops, actor
# lr 2e-6; not kept as a file: the run is deterministic, the first command remakes it) for the
# paths of mean speed < 0.5 m/s in evaluate.py's rollouts (the stand skill still takes those within
# 0.4 m of their start). Not trained further (iterations 0 with init_from: the script writes the
# three policies with this config; checkpoints/locomotion.pt until phase 20, --out keeps that one):
#   python train_locomotion.py --config configs/train_locomotion_phase18.yaml --out out/phase18_b_it300.pt --p-stop 0.15
#   python train_locomotion.py --config configs/train_locomotion_phase19.yaml --out out/locomotion_phase19.pt
out: checkpoints/locomotion.pt
init_from: checkpoints/locomotion_v6.pt
fast_from: checkpoints/locomotion_fast_v1.pt
fast_speed: 1.3
slow_from: out/phase18_b_it300.pt
slow_below: 0.5
iterations: 0
lead: 3.5
lead_cross: 1.0
stand_radius: 0.4
critic_warmup: 3
workers: 1
minibatch: 256
actor_lr: 1.0e-6
task_lr: 2.0e-5
noise_start: 0.005
noise_end: 0.005
w_vel: 0.3
speed_max: 2.5
init_clips: [humanoid3d_walk.txt, walker/0walk_forward.txt, walker/turn_left0.txt,
             walker/turn_left1.txt, walker/turn_right0.txt, walker/turn_right1.txt]
p_slow: 0.25
p_case_start: 0.5
real_paths: [demo/demo_tracks.npz, ../shared/data/eth_ucy/zara1/train/crowds_zara03_train.txt,
             ../shared/data/eth_ucy/zara1/train/uni_examples_train.txt]
p_real_paths: 0.25
