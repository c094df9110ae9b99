# Experiment (not the committed checkpoints): the settings of the LocoVals before issue 33 (labelled
# by locomotion_v6.pt from the _train portions; docs/experiments.md) plus 20 % jagged paths as hard
# negatives, so that an EmLoco-trained predictor cannot exploit the LocoVal with zigzag heads.
#   python train_locoval.py --config configs/train_locoval_jagged.yaml
real_paths: [demo/demo_tracks.npz, ../shared/data/eth_ucy/zara1/train/crowds_zara03_train.txt,
             ../shared/data/eth_ucy/zara1/train/uni_examples_train.txt]
poses: out/demo_poses_filtered.npz
eth_ucy: ../shared/data/eth_ucy
p_jagged: 0.2
cache: out/locoval_pairs_jagged.npz
out_dir: out/locoval_jagged
# labelled by the humanoid of the LocoVals before issue 33 (locomotion_v6.pt = phase 11; locomotion_v2.pt until 2026-12-15)
policy: checkpoints/locomotion_v6.pt
