# Experiment (not the committed checkpoints): the committed LocoVals' settings, labelled by rollouts
# of the phase-7 humanoid checkpoints/locomotion_v3.pt (sha256 6c4275d207ecacf2...) instead of
# locomotion_v2.pt (checkpoints/README.md, "LocoVal relabelled by phase 7"):
#   python train_locoval.py --config configs/train_locoval_v3.yaml     # ~26 min of rollouts on 2 cores
#   LOCOVALS=out/locoval_v3 TAG=_v3 bash run_tables.sh eth_ucy_emloco  # (and eth_ucy_zero_shot)
policy: checkpoints/locomotion_v3.pt
cache: out/locoval_pairs_v3.npz
out_dir: out/locoval_v3
real_paths: [demo/demo_tracks.npz, ../shared/data/eth_ucy/zara1/train/crowds_zara03_train.txt,
             ../shared/data/eth_ucy/zara1/train/uni_examples_train.txt]
poses: out/demo_poses_filtered.npz
eth_ucy: ../shared/data/eth_ucy
