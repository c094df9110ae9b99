# Phase 18 (see checkpoints/README.md): phase 17's slow skill (checkpoints/locomotion_slow_v1.pt,
# phase 16 A iteration 161) trained on with a smaller actor lr (2e-6), on phase 16's steady slow
# paths (A) or with stops among them (B, p_stop 0.15). One worker each, side by side; B's iteration
# 400 is checkpoints/locomotion_slow_v2.pt, its iteration 723 locomotion_slow_v3.pt (both runs resumed
# with --resume true --iterations 600 and stopped by hand at 480; B then resumed to 800 and to 1200):
#   A  python train_locomotion.py --config configs/train_locomotion_phase18.yaml
#   B  python train_locomotion.py --config configs/train_locomotion_phase18.yaml --out out/phase18_b.pt --p-stop 0.15
out: out/phase18_a.pt
init_from: checkpoints/locomotion_slow_v1.pt
iterations: 300
lead: 3.5
lead_cross: 1.0
stand_radius: 0.4
critic_warmup: 3
workers: 1
minibatch: 256
actor_lr: 2.0e-6
task_lr: 5.0e-6
noise_start: 0.005
noise_end: 0.005
w_vel: 0.6
max_dist: 1.0
speed_min: 0.15
speed_max: 0.6
p_stop: 0.0
p_sharp: 0.0
init_clips: [humanoid3d_walk.txt, walker/0walk_forward.txt]
p_slow: 0.0
p_case_start: 1.0
p_real_paths: 0.0
