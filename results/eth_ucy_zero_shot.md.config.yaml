metrics:
- out/tables/eth_ucy/eth/seed0/metrics.json
- out/tables/eth_ucy/hotel/seed0/metrics.json
- out/tables/eth_ucy/univ/seed0/metrics.json
- out/tables/eth_ucy/zara1/seed0/metrics.json
- out/tables/eth_ucy/zara2/seed0/metrics.json
names:
- eth
- hotel
- univ
- zara1
- zara2
title: 'ETH/UCY test splits, 20-head trajectory-only predictor (alpha = 0; configs/htp_eth_ucy.yaml:
  to early stopping), filtered zero-shot by the traj_vel LocoVal (checkpoints) with
  the paper''s rule and ours (median); seeds 0'
row_label: scene
kind: filter
mean: true
out: out/results/eth_ucy_zero_shot.md
seed: 0
