# Phase 16 (an experiment; see checkpoints/README.md): the slow skill again (phase 15 fell), on an
# easier distribution: steady slow paths only (generated at 0.15-0.6 m/s, no stops, no sharp
# turns), every episode from evaluate.py's start at the path's own speed, actor lr 5e-6 (half of
# phase 15's). One worker each, side by side: A on the clip's clock, B with the speed-set clock
# down to half the clip's rate:
#   A  python train_locomotion.py --config configs/train_locomotion_phase16.yaml
#   B  python train_locomotion.py --config configs/train_locomotion_phase16.yaml --out out/phase16_b.pt --phase-speed 1.0 --phase-min 0.5
out: out/phase16_a.pt
init_from: checkpoints/locomotion_v6.pt
iterations: 3000
lead: 3.5
lead_cross: 1.0
stand_radius: 0.4
critic_warmup: 3
workers: 1
minibatch: 256
actor_lr: 5.0e-6
task_lr: 1.0e-5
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
