# Phase 4 (an experiment, not committed; see checkpoints/README.md): phase 3's settings plus the
# optional root-velocity reward term (w_vel), from phase 3's checkpoint after 486 iterations:
#   python train_locomotion.py --config configs/train_locomotion_phase3.yaml --iterations 486
#   python train_locomotion.py --config configs/train_locomotion_phase4.yaml --iterations 798
init_from: out/locomotion_phase3.pt
out: out/locomotion_phase4.pt
iterations: 3000
actor_lr: 1.0e-6
task_lr: 1.0e-4
noise_start: 0.005
noise_end: 0.005
critic_warmup: 10
w_vel: 0.3
speed_max: 2.5
init_clips: [humanoid3d_walk.txt, walker/0walk_forward.txt, walker/turn_left0.txt,
             walker/turn_left1.txt, walker/turn_right0.txt, walker/turn_right1.txt]
p_slow: 0.15
real_paths: [demo/demo_tracks.npz, ../shared/data/eth_ucy/zara1/train/crowds_zara03_train.txt,
             ../shared/data/eth_ucy/zara1/train/uni_examples_train.txt]
p_real_paths: 0.25
