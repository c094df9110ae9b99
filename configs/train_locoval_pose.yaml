# The settings of the committed pose LocoVal checkpoints/locoval_traj_vel_pose.pt (see checkpoints/README.md):
#   python train_locoval.py --config configs/train_locoval_pose.yaml --out-dir out/locoval_pose
# As configs/train_locoval_committed.yaml (the same pairs, labelled by checkpoints/locomotion.pt, in the
# same cache), but 60,000 training pairs instead of 12,000 and five networks of 3 x 256 whose mean scores:
# the pose variant's AUC of success grows with the pairs (docs/experiments.md V11: 0.912 / 0.926 / 0.937
# on validation for 10.8k / 21.6k / 32.4k), and the ensemble was chosen on validation BCE (V10).
# Its first 12,000 pairs are the committed config's, so either config reuses the other's labels.
policy: checkpoints/locomotion.pt
cache: out/locoval_pairs.npz
variants: [traj_vel_pose]
n_pairs: 60000
hidden: [256, 256, 256]
ensemble: 5
real_paths: [demo/demo_tracks.npz]
eth_ucy_train: true
poses: out/demo_poses_filtered.npz
eth_ucy: ../shared/data/eth_ucy
out_dir: out/locoval_pose
