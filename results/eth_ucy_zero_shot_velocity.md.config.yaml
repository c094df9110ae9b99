metrics:
- out/tables/eth_ucy/eth/seed0/metrics_velocity.json
- out/tables/eth_ucy/eth/seed1/metrics_velocity.json
- out/tables/eth_ucy/eth/seed2/metrics_velocity.json
- out/tables/eth_ucy/hotel/seed0/metrics_velocity.json
- out/tables/eth_ucy/hotel/seed1/metrics_velocity.json
- out/tables/eth_ucy/hotel/seed2/metrics_velocity.json
- out/tables/eth_ucy/univ/seed0/metrics_velocity.json
- out/tables/eth_ucy/univ/seed1/metrics_velocity.json
- out/tables/eth_ucy/univ/seed2/metrics_velocity.json
- out/tables/eth_ucy/zara1/seed0/metrics_velocity.json
- out/tables/eth_ucy/zara1/seed1/metrics_velocity.json
- out/tables/eth_ucy/zara1/seed2/metrics_velocity.json
- out/tables/eth_ucy/zara2/seed0/metrics_velocity.json
- out/tables/eth_ucy/zara2/seed1/metrics_velocity.json
- out/tables/eth_ucy/zara2/seed2/metrics_velocity.json
names:
- eth
- eth
- eth
- hotel
- hotel
- hotel
- univ
- univ
- univ
- zara1
- zara1
- zara1
- zara2
- zara2
- zara2
title: 'ETH/UCY test splits, 20-head trajectory-only predictor (alpha = 0; configs/htp_eth_ucy.yaml:
  to early stopping), filtered zero-shot by our velocity-aware traj_vel LocoVal (checkpoints/locoval_traj_vel_velocity.pt)
  with the paper''s rule and ours (median); seeds 0 1 2'
row_label: scene
kind: filter
mean: true
out: results/eth_ucy_zero_shot_velocity.md
seed: 0
