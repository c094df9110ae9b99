# Phase 3 (see checkpoints/README.md): continues locomotion_v1.pt (then the committed checkpoint)
# with slow / standing episodes and real train-split paths added:
#   python train_locomotion.py --config configs/train_locomotion_phase3.yaml
# Real paths: the demo's train split and the two ETH/UCY recordings in no test split used here
# (zara03, uni_examples), as for the LocoVal, so hotel / univ / zara1 / zara2 test futures stay unseen.
init_from: checkpoints/locomotion_v1.pt
out: out/locomotion_phase3.pt
iterations: 3000
actor_lr: 1.0e-6
task_lr: 1.0e-4
noise_start: 0.005
noise_end: 0.005
critic_warmup: 5
speed_max: 2.5
init_clips: [humanoid3d_walk.txt, walker/0walk_forward.txt, walker/turn_left0.txt,
             walker/turn_left1.txt, walker/turn_right0.txt, walker/turn_right1.txt]
p_slow: 0.15
real_paths: [demo/demo_tracks.npz, ../shared/data/eth_ucy/zara1/train/crowds_zara03_train.txt,
             ../shared/data/eth_ucy/zara1/train/uni_examples_train.txt]
p_real_paths: 0.25
