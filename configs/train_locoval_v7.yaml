# An experiment (see checkpoints/README.md, "locoval_v7"): the committed settings
# (configs/train_locoval_committed.yaml) labelled by phase 14 (phase 11 + the fast skill for paths
# of >= 1.3 m/s; checkpoints/locomotion.pt when it ran, rewritten to out/ by the first command since
# phase 17) instead of phase 11:
#   python train_locomotion.py --config configs/train_locomotion_phase14.yaml --out out/locomotion_phase14.pt
#   python train_locoval.py --config configs/train_locoval_v7.yaml
policy: out/locomotion_phase14.pt
cache: out/locoval_pairs_v7.npz
out_dir: out/locoval_v7
real_paths: [demo/demo_tracks.npz, ../shared/data/eth_ucy/zara1/train/crowds_zara03_train.txt,
             ../shared/data/eth_ucy/zara1/train/uni_examples_train.txt]
poses: out/demo_poses_filtered.npz
eth_ucy: ../shared/data/eth_ucy
