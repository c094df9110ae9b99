# The settings of the committed checkpoints/locoval_traj.pt and locoval_traj_vel.pt (see checkpoints/README.md;
# the pose LocoVal: configs/train_locoval_pose.yaml, from the same cache):
#   python train_locoval.py --config configs/train_locoval_committed.yaml --out-dir out/locoval
# Labelled by rollouts of the committed humanoid checkpoints/locomotion.pt (each checkpoint records
# its sha256). Real paths: the demo tracks' train split and the whole ETH/UCY training recordings
# (crowds_zara03, uni_examples: common/cases.py RECORDING_ROLES), so no validation or test
# recording is seen. j0 also from the demo's converted train-split poses (run_all.sh makes them).
# The report on the test recordings: the final measurement (eth_role val while choosing).
policy: checkpoints/locomotion.pt
variants: [traj, traj_vel]
cache: out/locoval_pairs.npz
real_paths: [demo/demo_tracks.npz]
eth_ucy_train: true
poses: out/demo_poses_filtered.npz
eth_ucy: ../shared/data/eth_ucy
eth_role: test
