# Phase 15 (an experiment; see checkpoints/README.md): a slow skill. The walk (phase 11,
# checkpoints/locomotion_v6.pt) cannot walk slower than ~0.5-0.6 m/s: on ETH/UCY paths of mean speed
# 0.2-0.5 m/s it stays up but walks ahead of the path (mean error 0.4-0.6 m). Trained here on slow
# paths only (generated at 0.1-0.6 m/s, stops 20 %), actor lr 1e-5 (as the fast skill), episodes
# ended 1 m off the path. One worker each, side by side: A on the clip's clock, B with the
# speed-set clock allowed down to half the clip's rate; stopped by hand after 411 / 476 iterations:
# they fall on most slow paths (checkpoints/README.md), nothing kept:
#   A  python train_locomotion.py --config configs/train_locomotion_phase15.yaml
#   B  python train_locomotion.py --config configs/train_locomotion_phase15.yaml --out out/phase15_b.pt --phase-speed 1.0 --phase-min 0.5
out: out/phase15_a.pt
init_from: checkpoints/locomotion_v6.pt
iterations: 3000
lead: 3.5
lead_cross: 1.0
stand_radius: 0.4
critic_warmup: 3
workers: 1
minibatch: 256
actor_lr: 1.0e-5
task_lr: 2.0e-5
noise_start: 0.005
noise_end: 0.005
w_vel: 0.6
max_dist: 1.0
speed_min: 0.1
speed_max: 0.6
p_stop: 0.2
p_sharp: 0.05
init_clips: [humanoid3d_walk.txt, walker/0walk_forward.txt]
p_slow: 0.0
p_case_start: 0.5
p_real_paths: 0.0
