# Phase 10 (see checkpoints/README.md): the phase-8 policy (checkpoints/locomotion_v4.pt) shown the
# path with an outer-loop lead across it as well (`lead_cross`, common/humanoid.py).
# checkpoints/locomotion_v5.pt is phase 8's policy with lead 3.5 and lead_cross 1, not trained further
# (iterations 0 with init_from: the script writes the policy with this config), chosen on the
# validation files among lead 2.5-3.5 x lead_cross 0-1.5:
#   python train_locomotion.py --config configs/train_locomotion_phase10.yaml
# (phase 11, configs/train_locomotion_phase11.yaml, adds the stand skill to it)
# Tried and not kept: PPO on with the cross lead (the settings below with --iterations 2000, from
# init_from = policy, critic and normalisers, fresh optimisers; one worker each, side by side):
#   A  ... --out out/phase10_a.pt --iterations 2000 --lead 3.0 --lead-cross 1.0   (stopped after 1034)
#   B  ... --out out/phase10_b.pt --iterations 2000 --lead 3.0 --lead-cross 0.5   (stopped after 687)
# validation mean of the three 0.627 / 0.612 / 0.598 / 0.598 for A at 250 / 500 / 750 / 1000
# iterations, 0.606 / 0.610 for B at 250 / 500, against 0.627 for A's setting untrained: the
# training kept it up more often but followed fewer paths.
out: checkpoints/locomotion_v5.pt
init_from: checkpoints/locomotion_v4.pt
iterations: 0
lead: 3.5
lead_cross: 1.0
critic_warmup: 3
workers: 1
minibatch: 256
actor_lr: 1.0e-6
task_lr: 2.0e-5
noise_start: 0.005
noise_end: 0.005
w_vel: 0.3
speed_max: 2.5
init_clips: [humanoid3d_walk.txt, walker/0walk_forward.txt, walker/turn_left0.txt,
             walker/turn_left1.txt, walker/turn_right0.txt, walker/turn_right1.txt]
p_slow: 0.25
p_case_start: 0.5
real_paths: [demo/demo_tracks.npz, ../shared/data/eth_ucy/zara1/train/crowds_zara03_train.txt,
             ../shared/data/eth_ucy/zara1/train/uni_examples_train.txt]
p_real_paths: 0.25
