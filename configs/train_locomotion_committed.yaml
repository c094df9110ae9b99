# The settings of checkpoints/locomotion_v1.pt (phases 1-2; see checkpoints/README.md):
#   python train_locomotion.py --config configs/train_locomotion_committed.yaml --iterations 547
actor_lr: 1.0e-6
speed_max: 2.5
init_clips: [humanoid3d_walk.txt, walker/0walk_forward.txt, walker/turn_left0.txt,
             walker/turn_left1.txt, walker/turn_right0.txt, walker/turn_right1.txt]
