# LocoVals labelled by the current humanoid (checkpoints/locomotion.pt, sha256 a49eca257285da6c...):
# the committed settings otherwise. Not used by the committed HTP checkpoints and result tables,
# which rest on checkpoints/locoval_*.pt (labelled by locomotion_v1.pt); see checkpoints/README.md.
#   python train_locoval.py --config configs/train_locoval_v2.yaml
real_paths: [demo/demo_tracks.npz, ../shared/data/eth_ucy/zara1/train/crowds_zara03_train.txt,
             ../shared/data/eth_ucy/zara1/train/uni_examples_train.txt]
poses: out/demo_poses_filtered.npz
eth_ucy: ../shared/data/eth_ucy
policy: checkpoints/locomotion.pt
cache: out/locoval_pairs_v2.npz
out_dir: checkpoints/locoval_v2
