# Phase 8 (an experiment; see checkpoints/README.md): phase 7's run A (then the committed
# checkpoint, now checkpoints/locomotion_v3.pt, written as out/phase7_a.pt) continued with --resume true from its
# iteration 3300 with the outer-loop lead of the task input (`lead`: the policy sees the path moved
# by lead x the along-path part of (target now - root), none on paths slower than 0.3 m/s). A probe
# on the frozen phase-7 policy, validation files (ETH/UCY val success / no fall, standing no fall,
# generator val success / no fall): lead 0: 41 / 97 %, 98 %, 21 / 91 %; lead 2: 51 / 93 %, 98 %,
# 26 / 85 %; lead 3: 51 / 91 %, 98 %, 29 / 68 %: it follows better and falls more, so it is trained
# with it. One worker each, side by side:
#   A  python train_locomotion.py --config configs/train_locomotion_phase8.yaml --out out/phase8_a.pt --resume true
#   B  python train_locomotion.py --config configs/train_locomotion_phase8.yaml --out out/phase8_b.pt --resume true --lead 3.0
# (out/phase8_{a,b}.pt{,.resume.pt,.csv} start as copies of out/phase7_a.pt's).
out: out/phase8_a.pt
iterations: 5000
lead: 2.0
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
