# The previous LocoVals, checkpoints/locoval_v1/ (see checkpoints/README.md): the committed settings,
# labelled by the previous humanoid checkpoints/locomotion_v1.pt (sha256 6779aff294d63fe3...).
#   python train_locoval.py --config configs/train_locoval_v1.yaml
real_paths: [demo/demo_tracks.npz, ../shared/data/eth_ucy/zara1/train/crowds_zara03_train.txt,
             ../shared/data/eth_ucy/zara1/train/uni_examples_train.txt]
poses: out/demo_poses_filtered.npz
eth_ucy: ../shared/data/eth_ucy
policy: checkpoints/locomotion_v1.pt
cache: out/locoval_pairs_v1.npz
out_dir: checkpoints/locoval_v1
