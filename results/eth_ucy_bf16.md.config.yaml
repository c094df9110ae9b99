metrics:
- out/tables/eth_ucy/eth/seed0/metrics.json
- out/tables/eth_ucy_bf16/eth/seed0/metrics.json
- out/tables/eth_ucy/eth/seed1/metrics.json
- out/tables/eth_ucy_bf16/eth/seed1/metrics.json
- out/tables/eth_ucy/eth/seed2/metrics.json
- out/tables/eth_ucy_bf16/eth/seed2/metrics.json
- out/tables/eth_ucy/hotel/seed0/metrics.json
- out/tables/eth_ucy_bf16/hotel/seed0/metrics.json
- out/tables/eth_ucy/hotel/seed1/metrics.json
- out/tables/eth_ucy_bf16/hotel/seed1/metrics.json
- out/tables/eth_ucy/hotel/seed2/metrics.json
- out/tables/eth_ucy_bf16/hotel/seed2/metrics.json
- out/tables/eth_ucy/univ/seed0/metrics.json
- out/tables/eth_ucy_bf16/univ/seed0/metrics.json
- out/tables/eth_ucy/univ/seed1/metrics.json
- out/tables/eth_ucy_bf16/univ/seed1/metrics.json
- out/tables/eth_ucy/univ/seed2/metrics.json
- out/tables/eth_ucy_bf16/univ/seed2/metrics.json
- out/tables/eth_ucy/zara1/seed0/metrics.json
- out/tables/eth_ucy_bf16/zara1/seed0/metrics.json
- out/tables/eth_ucy/zara1/seed1/metrics.json
- out/tables/eth_ucy_bf16/zara1/seed1/metrics.json
- out/tables/eth_ucy/zara1/seed2/metrics.json
- out/tables/eth_ucy_bf16/zara1/seed2/metrics.json
- out/tables/eth_ucy/zara2/seed0/metrics.json
- out/tables/eth_ucy_bf16/zara2/seed0/metrics.json
- out/tables/eth_ucy/zara2/seed1/metrics.json
- out/tables/eth_ucy_bf16/zara2/seed1/metrics.json
- out/tables/eth_ucy/zara2/seed2/metrics.json
- out/tables/eth_ucy_bf16/zara2/seed2/metrics.json
names:
- 'eth: fp32, batch 128'
- 'eth: bf16, batch 512'
- 'eth: fp32, batch 128'
- 'eth: bf16, batch 512'
- 'eth: fp32, batch 128'
- 'eth: bf16, batch 512'
- 'hotel: fp32, batch 128'
- 'hotel: bf16, batch 512'
- 'hotel: fp32, batch 128'
- 'hotel: bf16, batch 512'
- 'hotel: fp32, batch 128'
- 'hotel: bf16, batch 512'
- 'univ: fp32, batch 128'
- 'univ: bf16, batch 512'
- 'univ: fp32, batch 128'
- 'univ: bf16, batch 512'
- 'univ: fp32, batch 128'
- 'univ: bf16, batch 512'
- 'zara1: fp32, batch 128'
- 'zara1: bf16, batch 512'
- 'zara1: fp32, batch 128'
- 'zara1: bf16, batch 512'
- 'zara1: fp32, batch 128'
- 'zara1: bf16, batch 512'
- 'zara2: fp32, batch 128'
- 'zara2: bf16, batch 512'
- 'zara2: fp32, batch 128'
- 'zara2: bf16, batch 512'
- 'zara2: fp32, batch 128'
- 'zara2: bf16, batch 512'
title: 'ETH/UCY test splits, K = 20, trained to early stopping, seeds 0 1 2: configs/htp_eth_ucy.yaml
  (fp32, batch 128, lr 5e-4) and configs/htp_eth_ucy_bf16.yaml (bf16, batch 512, lr
  1e-3); mean score by checkpoints/locoval_traj_vel.pt'
row_label: 'scene: training'
kind: motion
mean: true
out: results/eth_ucy_bf16.md
seed: 0
