# The settings of the committed checkpoints/locoval_*.pt (see checkpoints/README.md):
#   python train_locoval.py --config configs/train_locoval_committed.yaml --out-dir out/locoval
# Labelled by rollouts of the humanoid checkpoints/locomotion_v6.pt (sha256 b83a636d1c5c31c4: the walk
# + the stand skill, without the slow and fast skills of checkpoints/locomotion.pt).
policy: checkpoints/locomotion_v6.pt
# Real train-split paths: the demo tracks' train split and the two ETH/UCY recordings that are in
# no test split used here (zara03, uni_examples), so hotel / univ / zara1 / zara2 test futures stay
# unseen. j0 also from the demo's converted train-split poses (run_all.sh makes them).
real_paths: [demo/demo_tracks.npz, ../shared/data/eth_ucy/zara1/train/crowds_zara03_train.txt,
             ../shared/data/eth_ucy/zara1/train/uni_examples_train.txt]
poses: out/demo_poses_filtered.npz
eth_ucy: ../shared/data/eth_ucy
