# Experiment (not the committed checkpoints): the settings of the LocoVals before issue 33 (labelled
# by locomotion_v6.pt from the _train portions; docs/experiments.md) and labelled pairs, with five
# traj_vel networks of seeds 0-4 in one checkpoint that scores their mean (an EmLoco predictor
# exploits one network's blind spots; `bash run_tables.sh eth_ucy_ensemble`).
#   python train_locoval.py --config configs/train_locoval_ensemble.yaml
real_paths: [demo/demo_tracks.npz, ../shared/data/eth_ucy/zara1/train/crowds_zara03_train.txt,
             ../shared/data/eth_ucy/zara1/train/uni_examples_train.txt]
poses: out/demo_poses_filtered.npz
eth_ucy: ../shared/data/eth_ucy
policy: checkpoints/locomotion_v6.pt        # the humanoid the LocoVals were labelled by before issue 33
ensemble: 5
variants: [traj_vel]
out_dir: out/locoval_ensemble
cache: out/locoval_pairs_v6.npz
