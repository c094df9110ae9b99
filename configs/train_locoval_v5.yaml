# Experiment (not the committed checkpoints): the committed LocoVals' settings, labelled by rollouts
# of the phase-10 humanoid checkpoints/locomotion_v5.pt (sha256 78e7e20267d34af4...; lead 3.5, lead_cross 1) instead of
# locomotion_v2.pt (checkpoints/README.md, "LocoVal relabelled by phase 10"):
#   python train_locoval.py --config configs/train_locoval_v5.yaml
#   MIN_SPEED=0.3 LOCOVALS=out/locoval_v5 TAG=_v5_minspeed bash run_tables.sh eth_ucy_emloco
policy: checkpoints/locomotion_v5.pt
cache: out/locoval_pairs_v5.npz
out_dir: out/locoval_v5
real_paths: [demo/demo_tracks.npz, ../shared/data/eth_ucy/zara1/train/crowds_zara03_train.txt,
             ../shared/data/eth_ucy/zara1/train/uni_examples_train.txt]
poses: out/demo_poses_filtered.npz
eth_ucy: ../shared/data/eth_ucy
