# Phase 9 (an experiment; see checkpoints/README.md): phase 8's run B (the committed checkpoint,
# checkpoints/locomotion.pt, written as out/phase8_b.pt) continued with --resume true from its
# iteration 4619: its training curve was still rising at the end (means of 150 iterations over its
# last 450: return 76.3 -> 78.9, falls 42 -> 39 %). One worker each, side by side:
#   A  python train_locomotion.py --config configs/train_locomotion_phase9.yaml --out out/phase9_a.pt --resume true
#   B  python train_locomotion.py --config configs/train_locomotion_phase9.yaml --out out/phase9_b.pt --resume true --lead 4.0
# (out/phase9_{a,b}.pt{,.resume.pt,.csv} start as copies of out/phase8_b.pt's; on the frozen
# phase-8 policy, validation mean of the three: lead 3 0.607, lead 4 0.600, lead 5 0.593).
# Result (validation files of checkpoints/README.md, mean of the three): phase 8 0.607, A at
# iteration 5300 0.603, B 0.571: no gain, neither kept (both were started with iterations 6000 and
# stopped by hand after 5300; this value gives the same runs).
out: out/phase9_a.pt
iterations: 5300
lead: 3.0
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
