metrics:
- out/tables/demo_k20/alpha0_seed0.metrics_pose.json
- out/tables/demo_k20/alpha0_seed1.metrics_pose.json
- out/tables/demo_k20/alpha0_seed2.metrics_pose.json
- out/tables/demo_k20/alpha0.1_seed0.metrics_pose.json
- out/tables/demo_k20/alpha0.1_seed1.metrics_pose.json
- out/tables/demo_k20/alpha0.1_seed2.metrics_pose.json
- out/tables/demo_k20/alpha1_seed0.metrics_pose.json
- out/tables/demo_k20/alpha1_seed1.metrics_pose.json
- out/tables/demo_k20/alpha1_seed2.metrics_pose.json
names:
- alpha = 0
- alpha = 0
- alpha = 0
- alpha = 0.1
- alpha = 0.1
- alpha = 0.1
- alpha = 1
- alpha = 1
- alpha = 1
title: Demo test split, K = 20, 60 epochs, seeds 0-2; mean score by the pose LocoVal
row_label: predictor
kind: motion
mean: false
out: results/demo_k20_motion.md
seed: 0
