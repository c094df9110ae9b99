# An experiment (see checkpoints/README.md, "locoval_v7"): the committed settings
# (configs/train_locoval_committed.yaml) labelled by phase 22 (checkpoints/locomotion.pt: phase 11 +
# the fast skill for paths of >= 1.3 m/s + the slow skill below 0.6 m/s) instead of phase 11:
#   python train_locoval.py --config configs/train_locoval_v8.yaml
policy: checkpoints/locomotion.pt
cache: out/locoval_pairs_v8.npz
out_dir: out/locoval_v8
real_paths: [demo/demo_tracks.npz, ../shared/data/eth_ucy/zara1/train/crowds_zara03_train.txt,
             ../shared/data/eth_ucy/zara1/train/uni_examples_train.txt]
poses: out/demo_poses_filtered.npz
eth_ucy: ../shared/data/eth_ucy
