metrics:
- out/tables/humanoid_val/loco_checkpoints_generator.npz.summary.json
- out/tables/humanoid_val/loco_checkpoints_eth_ucy_val.npz.summary.json
- out/tables/humanoid_val/loco_checkpoints_standing.npz.summary.json
- out/tables/humanoid_val/loco_humanoid_generator.npz.summary.json
- out/tables/humanoid_val/loco_humanoid_eth_ucy_val.npz.summary.json
- out/tables/humanoid_val/loco_humanoid_standing.npz.summary.json
names:
- "checkpoints/locomotion.pt \u2014 generated paths 0.3-2 m/s"
- "checkpoints/locomotion.pt \u2014 ETH/UCY val recordings"
- "checkpoints/locomotion.pt \u2014 standing (< 0.2 m/s)"
- "out/humanoid/locomotion.pt \u2014 generated paths 0.3-2 m/s"
- "out/humanoid/locomotion.pt \u2014 ETH/UCY val recordings"
- "out/humanoid/locomotion.pt \u2014 standing (< 0.2 m/s)"
title: 'Validation case files, 4.8 s rollouts (success: no fall and mean error <=
  0.3 m)'
row_label: 'humanoid: case file'
kind: locomotion
mean: false
out: out/results/humanoid_val.md
seed: 0
