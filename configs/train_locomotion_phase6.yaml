# Phase 6 (an experiment, not committed; see checkpoints/README.md): phase 5's run (then the committed
# checkpoint, now checkpoints/locomotion_v2.pt, written as out/exp_b.pt) continued with --resume true from its
# iteration 1557, one worker each, side by side:
#   A  python train_locomotion.py --config configs/train_locomotion_phase6.yaml --out out/phase6_a.pt --resume true
#   B  python train_locomotion.py --config configs/train_locomotion_phase6.yaml --out out/phase6_b.pt --resume true --w-vel 0.6
# (out/phase6_{a,b}.pt{,.resume.pt,.csv} start as copies of out/exp_b.pt's). A keeps phase 5's
# settings; B doubles the root-velocity term (the committed humanoid lags 0.2 m/s on a straight
# 1.2 m/s path and leads on a 0.6 m/s one).
out: out/phase6_a.pt
iterations: 3000
workers: 1
minibatch: 256
actor_lr: 1.0e-6
task_lr: 2.0e-5
noise_start: 0.005
noise_end: 0.005
critic_warmup: 0
w_vel: 0.3
speed_max: 2.5
init_clips: [humanoid3d_walk.txt, walker/0walk_forward.txt, walker/turn_left0.txt,
             walker/turn_left1.txt, walker/turn_right0.txt, walker/turn_right1.txt]
p_slow: 0.15
real_paths: [demo/demo_tracks.npz, ../shared/data/eth_ucy/zara1/train/crowds_zara03_train.txt,
             ../shared/data/eth_ucy/zara1/train/uni_examples_train.txt]
p_real_paths: 0.25
