metrics:
- out/tables/eth_ucy_emloco_v6_zara1/alpha0_seed0.metrics_traj_vel.json
- out/tables/eth_ucy_emloco_v6_zara1/alpha0_seed1.metrics_traj_vel.json
- out/tables/eth_ucy_emloco_v6_zara1/alpha0_seed2.metrics_traj_vel.json
- out/tables/eth_ucy_emloco_v6_zara1/alpha0.1_seed0.metrics_traj_vel.json
- out/tables/eth_ucy_emloco_v6_zara1/alpha0.1_seed1.metrics_traj_vel.json
- out/tables/eth_ucy_emloco_v6_zara1/alpha0.1_seed2.metrics_traj_vel.json
names:
- alpha = 0
- alpha = 0
- alpha = 0
- alpha = 0.1 (chosen on validation)
- alpha = 0.1 (chosen on validation)
- alpha = 0.1 (chosen on validation)
title: zara1 test split, K = 20, 6 epochs, seeds 0-2; mean score by the traj_vel LocoVal
row_label: predictor
kind: motion
mean: false
out: results/eth_ucy_emloco_v6_zara1_motion.md
seed: 0
