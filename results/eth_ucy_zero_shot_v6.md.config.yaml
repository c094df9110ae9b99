metrics:
- out/tables/eth_ucy/eth/seed0/metrics_v6.json
- out/tables/eth_ucy/hotel/seed0/metrics_v6.json
- out/tables/eth_ucy/univ/seed0/metrics_v6.json
- out/tables/eth_ucy/zara1/seed0/metrics_v6.json
- out/tables/eth_ucy/zara2/seed0/metrics_v6.json
names:
- eth
- hotel
- univ
- zara1
- zara2
title: "ETH/UCY test splits, 20-head trajectory-only predictor (alpha = 0), filtered\
  \ zero-shot by the traj_vel LocoVal (out/locoval_v6); mean \xB1 std over seeds 0"
row_label: scene
kind: filter
mean: true
out: results/eth_ucy_zero_shot_v6.md
seed: 0
