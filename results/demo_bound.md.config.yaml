data: out/demo_poses_filtered.npz
split: test
sweep_dir: out/tables/demo_k1
locovals:
- checkpoints/locoval_traj_vel_pose.pt
samples: 2000
seed: 0
out: results/demo_bound.md
figure: results/figures/demo_bound.png
