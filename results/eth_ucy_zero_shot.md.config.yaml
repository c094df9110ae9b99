metrics:
- out/tables/eth_ucy/eth/metrics.json
- out/tables/eth_ucy/hotel/metrics.json
- out/tables/eth_ucy/univ/metrics.json
- out/tables/eth_ucy/zara1/metrics.json
- out/tables/eth_ucy/zara2/metrics.json
names:
- eth
- hotel
- univ
- zara1
- zara2
title: ETH/UCY test splits, 20-head trajectory-only predictor (alpha = 0), filtered
  zero-shot by the traj_vel LocoVal
out: results/eth_ucy_zero_shot.md
seed: 0
