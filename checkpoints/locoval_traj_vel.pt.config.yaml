policy: checkpoints/locomotion_v6.pt
cache: out/locoval_pairs_v6.npz
out_dir: out/locoval_v6
variants:
- traj
- traj_vel
- traj_vel_pose
n_pairs: 12000
n_test: 2000
p_real: 0.3
p_unaligned: 0.5
p_jagged: 0.0
p_dataset_pose: 0.5
real_paths:
- demo/demo_tracks.npz
- ../shared/data/eth_ucy/zara1/train/crowds_zara03_train.txt
- ../shared/data/eth_ucy/zara1/train/uni_examples_train.txt
hard_cases: []
poses: out/demo_poses_filtered.npz
workers: 0
hidden:
- 256
- 256
ensemble: 1
lr: 0.001
weight_decay: 0.0001
epochs: 150
batch: 256
val_fraction: 0.1
eth_ucy: ../shared/data/eth_ucy
eth_scenes:
- hotel
- univ
- zara1
- zara2
seed: 0
