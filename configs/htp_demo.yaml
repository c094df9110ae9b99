# The demo data (run_all.sh makes out/demo_poses_filtered.npz): 9 observed + 12 predicted frames at
# 2.5 fps with SMPL-24 poses; EmLoco with the pose LocoVal.
data: out/demo_poses_filtered.npz
obs_len: 9
pred_len: 12
locoval: checkpoints/locoval_traj_vel_pose.pt
epochs: 60
