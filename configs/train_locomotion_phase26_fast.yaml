# Phase 26 K (see checkpoints/README.md) = checkpoints/locomotion_fast.pt at iteration 1,128: the fast
# skill of phase 25 (locomotion_fast_v3.pt: phase 24's fast skill trained on mixed paths of 0.6-2.4 m/s
# with the exploration rate, 377 iterations) trained on the same way with episodes ended 0.45 m off
# the path instead of 1 m (success needs a mean error <= 0.3 m; ended at 1 m the skill lags and
# loosens on the speed changes of walk-speed paths), one worker, seed 0. From iteration 290 on (a
# resume) `<out>` holds the moving average of the weights (ema 0.995 per iteration: single iterates
# of these runs swing by ~10 % in success):
#   python train_locomotion.py --config configs/train_locomotion_phase26_fast.yaml --iterations 290 --ema 0
#   python train_locomotion.py --config configs/train_locomotion_phase26_fast.yaml --resume true
#   # locomotion_fast.pt = out/phase26_k.pt after iteration 1,128 (copied by a watcher every 125;
#   # stopped at 557 and resumed once more; stopped for time at 1,605)
# J, side by side: episodes ended 0.6 m off the path, the average from iteration 665 on:
#   ... --out out/phase26_j.pt --max-dist 0.6 (--iterations 665 --ema 0, then --resume true; to 2,559)
out: out/phase26_k.pt
seed: 0
iterations: 4000
workers: 1
steps_per_worker: 1024
horizon: 4.8
gamma: 0.99
lam: 0.95
clip: 0.2
target_kl: 0.02
epochs: 4
minibatch: 1024
actor_lr: 1.0e-05
task_lr: 2.0e-05
critic_lr: 0.001
noise_start: 0.03
noise_end: 0.03
noise_anneal_iters: 200
exp_rate: 0.2
critic_warmup: 3
warm_start: true
init_from: checkpoints/locomotion_fast_v3.pt     # locomotion_fast.pt when the runs were made
pretrained: data/policies/humanoid3d/humanoid3d_walk.ckpt
heading_noise_deg: 30.0
init_clips:
- humanoid3d_walk.txt
- walker/0walk_forward.txt
init_poses: ''
p_init_poses: 0.5
real_paths: []
p_real_paths: 0.0
w_traj: 0.6
w_style: 0.4
style_clip: humanoid3d_walk.txt
w_power: 0.0002
w_vel: 0.6
max_dist: 0.45
lead: 3.5
lead_cross: 1.0
phase_speed: 1.0
phase_min: 1.0
fast_from: ''
fast_speed: 1.3
slow_from: ''
slow_below: 0.5
stand_radius: 0.4
speed_min: 0.6
speed_max: 2.4
p_stop: 0.0
p_sharp: 0.15
p_slow: 0.0
slow_speed: 0.3
p_case_start: 0.5
p_v0_free: 0.0
v0_free_max: 1.2
resume: true
ema: 0.995
