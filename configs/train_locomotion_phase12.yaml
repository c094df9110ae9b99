# Phase 12 (an experiment; see checkpoints/README.md): the committed policy (phase 10's weights,
# checkpoints/locomotion.pt, leads 3.5 / 1, stand skill 0.4 m) trained on with the speed-set phase
# clock (`phase_speed`, common/humanoid.py): on a path faster than the walk clip (~0.98 m/s) the
# phase, and with it the style reference, runs faster, up to 1.5 x. One worker each, side by side,
# stopped by hand after ~1,510 iterations; not kept (validation in checkpoints/README.md):
#   A  python train_locomotion.py --config configs/train_locomotion_phase12.yaml --out out/phase12_a.pt --phase-speed 1.0
#   B  python train_locomotion.py --config configs/train_locomotion_phase12.yaml --out out/phase12_b.pt --phase-speed 0.5
out: out/phase12_a.pt
init_from: checkpoints/locomotion.pt
iterations: 3000
phase_speed: 1.0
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
