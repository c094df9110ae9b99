# Experiment (not the committed checkpoints): the committed LocoVals' settings, labelled by rollouts
# of the phase-11 humanoid checkpoints/locomotion.pt (sha256 b83a636d1c5c31c4...; the stand skill, stand_radius
# 0.4) instead of locomotion_v2.pt (checkpoints/README.md, "Relabelled by phase 11"):
#   python train_locoval.py --config configs/train_locoval_v6.yaml
#   EXTRA_ALPHA= LOCOVALS=out/locoval_v6 TAG=_v6 bash run_tables.sh eth_ucy_emloco   (no alpha = 1 row)
policy: checkpoints/locomotion.pt
cache: out/locoval_pairs_v6.npz
out_dir: out/locoval_v6
real_paths: [demo/demo_tracks.npz, ../shared/data/eth_ucy/zara1/train/crowds_zara03_train.txt,
             ../shared/data/eth_ucy/zara1/train/uni_examples_train.txt]
poses: out/demo_poses_filtered.npz
eth_ucy: ../shared/data/eth_ucy
