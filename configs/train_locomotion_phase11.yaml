# Phase 11 (see checkpoints/README.md): phase 10's policy (checkpoints/locomotion_v5.pt, the same
# weights, leads and training settings) with the stand skill (common/humanoid.py): in evaluate.py's
# rollouts a path whose mean distance from its start is <= stand_radius is held by the fixed
# standing controller instead of the walk. Not trained further (iterations 0 with init_from: the
# script writes the policy with this config); stand_radius chosen on the validation files among
# 0.2 / 0.3 / 0.4 / 0.5 m:
#   python train_locomotion.py --config configs/train_locomotion_phase11.yaml
out: checkpoints/locomotion.pt
init_from: checkpoints/locomotion_v5.pt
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
