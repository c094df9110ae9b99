metrics:
- out/tables/humanoid/loco_generator.npz.summary.json
- out/tables/humanoid/loco_eth_ucy_test.npz.summary.json
- out/tables/humanoid/loco_standing.npz.summary.json
- out/tables/humanoid/loco_fast4x.npz.summary.json
names:
- generated paths 0.3-2 m/s
- ETH/UCY test recordings
- standing (< 0.2 m/s)
- x4 speed
title: 'checkpoints/locomotion.pt, 4.8 s rollouts (success: no fall and mean error
  <= 0.3 m)'
row_label: case file
kind: locomotion
mean: false
out: results/humanoid.md
seed: 0
