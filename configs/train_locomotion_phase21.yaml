# Phase 21 (see checkpoints/README.md): phase 18 B's slow skill at iteration 723
# (checkpoints/locomotion_slow_v3.pt) trained on as phase 18 B was (actor lr 2e-6, steady slow paths with 15 %
# stops, case starts), now with some episodes starting at a v_root0 that is not the path's first step
# (p_v0_free: a real case's v_root0 is its last observed step; on the slow validation futures the
# skill follows 13 % of those observed at >= 0.7 m/s). One worker; iteration 400 is
# checkpoints/locomotion_slow.pt (resumed with --resume true --iterations 700 after it):
#   python train_locomotion.py --config configs/train_locomotion_phase21.yaml
out: out/phase21_a.pt
init_from: checkpoints/locomotion_slow_v3.pt
iterations: 400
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
p_stop: 0.15
p_sharp: 0.0
init_clips: [humanoid3d_walk.txt, walker/0walk_forward.txt]
p_slow: 0.0
p_case_start: 1.0
p_real_paths: 0.0
p_v0_free: 0.3
v0_free_max: 1.2
