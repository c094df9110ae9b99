policy: checkpoints/locomotion.pt
cache: out/locoval_pairs.npz
out_dir: out/locoval_pose
variants:
- traj_vel_pose
label: plausibility
n_pairs: 60000
n_test: 2000
p_real: 0.3
p_unaligned: 0.5
p_jagged: 0.0
p_dataset_pose: 0.5
real_paths:
- demo/demo_tracks.npz
eth_ucy_train: true
hard_cases: []
poses: out/demo_poses_filtered.npz
workers: 0
hidden:
- 256
- 256
- 256
ensemble: 5
lr: 0.001
weight_decay: 0.0001
epochs: 150
batch: 256
val_fraction: 0.1
eth_ucy: ../shared/data/eth_ucy
eth_role: val
seed: 0
