# Phase 23 (see checkpoints/README.md): the fast skill (locomotion_fast_v1.pt, phase 13 C: a walk that
# falls on straight paths above ~1.5 m/s) trained on fast paths only (generated at 1.4-2.4 m/s, no
# stops, slow or real paths), episodes ended 1 m off the path, actor lr 1e-5. Variants, one worker
# each, side by side (all but F stopped early):
#   A  the style term against the run clip (3.5 m/s, a 0.8 s cycle), the phase clock at its cadence:
#      python train_locomotion.py --config configs/train_locomotion_phase23.yaml --out out/phase23_a.pt
#   B  the walk clip on the speed-set clock (as the fast skill), the style weight 0.4 -> 0.1:
#      ... --out out/phase23_b.pt --set style_clip=humanoid3d_walk.txt --set phase_speed=1.0 --set w_style=0.1
#   C  A with the whole batch per actor step: ... --out out/phase23_c.pt --minibatch 1024
#   D  the fast skill's own settings, the whole batch per step:
#      ... --out out/phase23_d.pt --minibatch 1024 --set style_clip=humanoid3d_walk.txt --set phase_speed=1.0
#   E  D at actor lr 3e-6: ... --out out/phase23_e.pt (D's flags) --actor-lr 3e-6
#   F  D with DeepMimic's exploration rate (a fifth of the steps explore, at noise 0.03) = locomotion_fast_v2.pt
#      at iteration 2,001:
#      ... --out out/phase23_f.pt (D's flags) --exp-rate 0.2 --noise-start 0.03 --noise-end 0.03
#   G  F at actor lr 3e-6: ... --out out/phase23_g.pt (F's flags) --actor-lr 3e-6
# (H, the walk trained the way of F, ran from configs/train_locomotion_phase22.yaml: checkpoints/README.md)
out: out/phase23_a.pt
init_from: checkpoints/locomotion_fast_v1.pt     # locomotion_fast.pt when the runs were made
iterations: 3000
style_clip: humanoid3d_run.txt
phase_speed: 0.0
w_style: 0.4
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
speed_min: 1.4
speed_max: 2.4
p_stop: 0.0
p_sharp: 0.05
init_clips: [humanoid3d_walk.txt, walker/0walk_forward.txt]
p_slow: 0.0
p_case_start: 0.5
p_real_paths: 0.0
