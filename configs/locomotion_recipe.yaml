# Stage 1 in one command, from the shipped DeepMimic walk (docs/experiments.md H24):
#   python train_locomotion.py --recipe configs/locomotion_recipe.yaml --out-dir out/humanoid
# Phases run in order into <out-dir>/<name>.pt; a killed run resumes where it stopped. It uses what
# the 26 phases of checkpoints/locomotion.pt taught (docs/experiments.md H1-H22):
#   - DeepMimic's exploration rate: a fifth of the control steps explore at noise 0.03, the whole
#     batch per actor step, actor lr 1e-5 (H19: the tiny trust region was the block);
#   - the outer-loop lead 3.5 along / 1 across the path (H6, H9) and the fixed stand skill (H10);
#   - skills by speed: a fast skill (speed-set clock) from 0.7 m/s, a slow skill below (H13-H22);
#   - the fast skill's episodes end 0.45 m off the path, and every output is the moving average of
#     the weights (H22).
# Real paths: the futures of the ETH/UCY training recordings only (common/cases.py RECORDING_ROLES).
defaults:
  seed: 0
  workers: 2
  steps_per_worker: 1024
  minibatch: 2048            # the whole batch per actor step
  exp_rate: 0.2
  noise_start: 0.03
  noise_end: 0.03
  actor_lr: 1.0e-5
  task_lr: 2.0e-5
  critic_warmup: 3
  ema: 0.995
  lead: 3.5
  lead_cross: 1.0
  stand_radius: 0.4
  w_vel: 0.6
  eth_ucy_train: true
  p_real_paths: 0.25
  init_clips: [humanoid3d_walk.txt, walker/0walk_forward.txt, walker/turn_left0.txt,
               walker/turn_left1.txt, walker/turn_right0.txt, walker/turn_right1.txt]
phases:
  - name: walk               # the task inputs learned on every kind of path (they start at zero)
    iterations: 1200
    task_lr: 1.0e-4
    max_dist: 1.0
    speed_max: 2.5
    p_slow: 0.25
    p_case_start: 0.5
  - name: fast               # paths of 0.6-2.4 m/s, the clock set by the path's speed
    init_from: "@walk"
    iterations: 1600
    phase_speed: 1.0
    max_dist: 0.45
    speed_min: 0.6
    speed_max: 2.4
    p_stop: 0.0
    p_case_start: 0.5
    init_clips: [humanoid3d_walk.txt, walker/0walk_forward.txt]
  - name: slow               # steady slow paths with stops, from case starts at a speed of their own
    init_from: "@walk"
    iterations: 600
    exp_rate: 1.0
    noise_start: 0.005
    noise_end: 0.005
    minibatch: 256
    actor_lr: 5.0e-6
    task_lr: 1.0e-5
    max_dist: 1.0
    speed_min: 0.15
    speed_max: 0.7
    p_stop: 0.15
    p_sharp: 0.0
    p_case_start: 1.0
    p_v0_free: 0.3
    p_real_paths: 0.0
    init_clips: [humanoid3d_walk.txt, walker/0walk_forward.txt]
  - name: locomotion         # the humanoid: stand skill, slow skill below 0.7 m/s, fast skill from it
    init_from: "@walk"
    fast_from: "@fast"
    fast_speed: 0.7
    slow_from: "@slow"
    slow_below: 0.7
    iterations: 0
