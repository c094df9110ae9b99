# AMASS-style mocap (seed B.1 / Table 8): 30 fps, 12 observed + 30 predicted frames (0.4 + 1 s),
# SMPL-24 poses, 20 heads (minimum-over-heads loss). Data: the CMU clips of ../shared/data/cmu_mocap
# converted by convert_poses.py with held-out clips (run_tables.sh cmu). The LocoVal was trained for
# 4.8 s at 2.5 fps: the 1 s futures are resampled at 0.4 s and continued at their last velocity
# (common/locoval.py inputs_from_predictions), so it judges mostly where and how fast a head ends.
data: out/cmu_poses.npz
obs_len: 12
pred_len: 30
fps: 30.0
heads: 20
loss: min
locoval: checkpoints/locoval_traj_vel_pose.pt
epochs: 150
batch: 16
lr: 5.0e-4
