metrics:
- out/tables/eth_ucy/eth/seed0/metrics_velocity.json
- out/tables/eth_ucy_emloco_eth/alpha0.03_seed0.metrics_velocity.json
- out/tables/eth_ucy/eth/seed1/metrics_velocity.json
- out/tables/eth_ucy_emloco_eth/alpha0.03_seed1.metrics_velocity.json
- out/tables/eth_ucy/eth/seed2/metrics_velocity.json
- out/tables/eth_ucy_emloco_eth/alpha0.03_seed2.metrics_velocity.json
- out/tables/eth_ucy/hotel/seed0/metrics_velocity.json
- out/tables/eth_ucy_emloco_hotel/alpha0.03_seed0.metrics_velocity.json
- out/tables/eth_ucy/hotel/seed1/metrics_velocity.json
- out/tables/eth_ucy_emloco_hotel/alpha0.03_seed1.metrics_velocity.json
- out/tables/eth_ucy/hotel/seed2/metrics_velocity.json
- out/tables/eth_ucy_emloco_hotel/alpha0.03_seed2.metrics_velocity.json
- out/tables/eth_ucy/univ/seed0/metrics_velocity.json
- out/tables/eth_ucy_emloco_univ/alpha0.1_seed0.metrics_velocity.json
- out/tables/eth_ucy/univ/seed1/metrics_velocity.json
- out/tables/eth_ucy_emloco_univ/alpha0.1_seed1.metrics_velocity.json
- out/tables/eth_ucy/univ/seed2/metrics_velocity.json
- out/tables/eth_ucy_emloco_univ/alpha0.1_seed2.metrics_velocity.json
- out/tables/eth_ucy/zara1/seed0/metrics_velocity.json
- out/tables/eth_ucy_emloco_zara1/alpha0.1_seed0.metrics_velocity.json
- out/tables/eth_ucy/zara1/seed1/metrics_velocity.json
- out/tables/eth_ucy_emloco_zara1/alpha0.1_seed1.metrics_velocity.json
- out/tables/eth_ucy/zara1/seed2/metrics_velocity.json
- out/tables/eth_ucy_emloco_zara1/alpha0.1_seed2.metrics_velocity.json
- out/tables/eth_ucy/zara2/seed0/metrics_velocity.json
- out/tables/eth_ucy_emloco_zara2/alpha0.1_seed0.metrics_velocity.json
- out/tables/eth_ucy/zara2/seed1/metrics_velocity.json
- out/tables/eth_ucy_emloco_zara2/alpha0.1_seed1.metrics_velocity.json
- out/tables/eth_ucy/zara2/seed2/metrics_velocity.json
- out/tables/eth_ucy_emloco_zara2/alpha0.1_seed2.metrics_velocity.json
names:
- 'eth: alpha = 0'
- 'eth: alpha chosen on validation'
- 'eth: alpha = 0'
- 'eth: alpha chosen on validation'
- 'eth: alpha = 0'
- 'eth: alpha chosen on validation'
- 'hotel: alpha = 0'
- 'hotel: alpha chosen on validation'
- 'hotel: alpha = 0'
- 'hotel: alpha chosen on validation'
- 'hotel: alpha = 0'
- 'hotel: alpha chosen on validation'
- 'univ: alpha = 0'
- 'univ: alpha chosen on validation'
- 'univ: alpha = 0'
- 'univ: alpha chosen on validation'
- 'univ: alpha = 0'
- 'univ: alpha chosen on validation'
- 'zara1: alpha = 0'
- 'zara1: alpha chosen on validation'
- 'zara1: alpha = 0'
- 'zara1: alpha chosen on validation'
- 'zara1: alpha = 0'
- 'zara1: alpha chosen on validation'
- 'zara2: alpha = 0'
- 'zara2: alpha chosen on validation'
- 'zara2: alpha = 0'
- 'zara2: alpha chosen on validation'
- 'zara2: alpha = 0'
- 'zara2: alpha chosen on validation'
title: ETH/UCY test splits, K = 20, trained to early stopping (configs/htp_eth_ucy.yaml),
  seeds 0 1 2; EmLoco against checkpoints/locoval_traj_vel.pt, alpha chosen on validation
  (eth 0.03, hotel 0.03, univ 0.1, zara1 0.1, zara2 0.1); mean score by our velocity-aware
  traj_vel LocoVal (not trained against)
row_label: 'scene: predictor'
kind: motion
mean: true
out: results/eth_ucy_emloco_velocity.md
seed: 0
