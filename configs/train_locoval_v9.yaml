# An experiment (see checkpoints/README.md, "locoval_v9"): the committed settings
# (configs/train_locoval_committed.yaml) labelled by phase 26 (the committed checkpoints/locomotion.pt
# since 2026-12-15: the fast skill from 0.7 m/s, the slow skill below) instead of phase 11:
#   python train_locoval.py --config configs/train_locoval_v9.yaml
policy: checkpoints/locomotion.pt
cache: out/locoval_pairs_v9.npz
out_dir: out/locoval_v9
real_paths: [demo/demo_tracks.npz, ../shared/data/eth_ucy/zara1/train/crowds_zara03_train.txt,
             ../shared/data/eth_ucy/zara1/train/uni_examples_train.txt]
poses: out/demo_poses_filtered.npz
eth_ucy: ../shared/data/eth_ucy
