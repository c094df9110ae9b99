# Phase 26 (see checkpoints/README.md): phase 25 with phase 26 K's fast skill (checkpoints/locomotion_fast.pt:
# phase 25's fast skill trained on with episodes ended 0.45 m off the path, 1,128 iterations, the
# moving average of its weights) for the paths of mean speed >= 0.7 m/s, the slow skill below (both
# thresholds chosen on validation; the walk takes no paths now) in evaluate.py's rollouts. Not
# trained further (iterations 0 with init_from: the script writes the three policies with this config):
#   python train_locomotion.py --config configs/train_locomotion_phase26.yaml
out: checkpoints/locomotion.pt
init_from: checkpoints/locomotion_v6.pt
fast_from: checkpoints/locomotion_fast.pt
fast_speed: 0.7
slow_from: checkpoints/locomotion_slow.pt
slow_below: 0.7
iterations: 0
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
