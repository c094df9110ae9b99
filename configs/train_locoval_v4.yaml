# Experiment (not the committed checkpoints): the committed LocoVals' settings, labelled by rollouts
# of the phase-8 humanoid checkpoints/locomotion_v4.pt (sha256 2f9c275aee462f7a...; lead 3) instead of
# locomotion_v2.pt (checkpoints/README.md, "LocoVal relabelled by phase 8"):
#   python train_locoval.py --config configs/train_locoval_v4.yaml     # ~26 min of rollouts on 2 cores
#   LOCOVALS=out/locoval_v4 TAG=_v4 bash run_tables.sh eth_ucy_emloco  # (and eth_ucy_zero_shot)
policy: checkpoints/locomotion_v4.pt
cache: out/locoval_pairs_v4.npz
out_dir: out/locoval_v4
real_paths: [demo/demo_tracks.npz, ../shared/data/eth_ucy/zara1/train/crowds_zara03_train.txt,
             ../shared/data/eth_ucy/zara1/train/uni_examples_train.txt]
poses: out/demo_poses_filtered.npz
eth_ucy: ../shared/data/eth_ucy
