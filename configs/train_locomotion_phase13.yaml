# Phase 13 (an experiment; see checkpoints/README.md): the committed policy trained on fast paths
# only (generated at 1.2-2.2 m/s, no stops, no slow or real paths), to see whether PPO can move the
# walk's speed cap (~1.3 m/s on straight paths) when the batch is all fast episodes; root-velocity
# term doubled, the speed-set phase clock on. One worker each, side by side, A ending an episode 2 m
# off the path (as every phase), B 1 m off (lagging then ends an episode as a fall does); stopped
# after 868 / 547 iterations: no faster on straight paths (checkpoints/README.md):
#   A  python train_locomotion.py --config configs/train_locomotion_phase13.yaml --out out/phase13_a.pt
#   B  python train_locomotion.py --config configs/train_locomotion_phase13.yaml --out out/phase13_b.pt --max-dist 1.0
out: out/phase13_a.pt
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
w_vel: 0.6
speed_min: 1.2
speed_max: 2.2
p_stop: 0.0
p_sharp: 0.05
init_clips: [humanoid3d_walk.txt, walker/0walk_forward.txt]
p_slow: 0.0
p_case_start: 0.5
p_real_paths: 0.0
