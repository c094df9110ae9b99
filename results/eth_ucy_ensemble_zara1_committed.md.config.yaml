metrics:
- out/tables/eth_ucy_emloco_zara1/alpha0_seed0.metrics_committed.json
- out/tables/eth_ucy_emloco_zara1/alpha0_seed1.metrics_committed.json
- out/tables/eth_ucy_emloco_zara1/alpha0_seed2.metrics_committed.json
- out/tables/eth_ucy_emloco_zara1/alpha1_seed0.metrics_committed.json
- out/tables/eth_ucy_emloco_zara1/alpha1_seed1.metrics_committed.json
- out/tables/eth_ucy_emloco_zara1/alpha1_seed2.metrics_committed.json
- out/tables/eth_ucy_ensemble_zara1/alpha1_seed0.metrics_committed.json
- out/tables/eth_ucy_ensemble_zara1/alpha1_seed1.metrics_committed.json
- out/tables/eth_ucy_ensemble_zara1/alpha1_seed2.metrics_committed.json
names:
- alpha = 0
- alpha = 0
- alpha = 0
- alpha = 1 (committed LocoVal)
- alpha = 1 (committed LocoVal)
- alpha = 1 (committed LocoVal)
- alpha = 1 (ensemble of 5 LocoVals)
- alpha = 1 (ensemble of 5 LocoVals)
- alpha = 1 (ensemble of 5 LocoVals)
title: zara1 test split, K = 20, 6 epochs, seeds 0-2; mean score by the committed
  traj_vel LocoVal
row_label: predictor
kind: motion
mean: false
out: results/eth_ucy_ensemble_zara1_committed.md
seed: 0
