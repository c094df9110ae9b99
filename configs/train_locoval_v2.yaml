# The previous committed LocoVals, kept in checkpoints/locoval_v2/ (checkpoints/README.md): labelled
# by rollouts of checkpoints/locomotion_v2.pt (sha256 a49eca257285da6c...; the committed humanoid
# until phase 7). The experiments of README "Results" that name them were measured against these.
#   python train_locoval.py --config configs/train_locoval_v2.yaml
policy: checkpoints/locomotion_v2.pt
cache: out/locoval_pairs_v2.npz
out_dir: out/locoval_v2
# Real train-split paths: the demo tracks' train split and the two ETH/UCY recordings that are in
# no test split used here (zara03, uni_examples), so hotel / univ / zara1 / zara2 test futures stay
# unseen. j0 also from the demo's converted train-split poses (run_all.sh makes them).
real_paths: [demo/demo_tracks.npz, ../shared/data/eth_ucy/zara1/train/crowds_zara03_train.txt,
             ../shared/data/eth_ucy/zara1/train/uni_examples_train.txt]
poses: out/demo_poses_filtered.npz
eth_ucy: ../shared/data/eth_ucy
