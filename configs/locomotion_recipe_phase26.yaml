# The long recipe: checkpoints/locomotion.pt (phase 26) rebuilt from the shipped DeepMimic walk phase by
# phase, as it was made, as far as the history allows:
#   python train_locomotion.py --recipe configs/locomotion_recipe_phase26.yaml --out-dir out/humanoid_p26
# This is the record of how the committed humanoid was made: 26 phases run by hand on 2 cores (2026-12-14/15;
# docs/experiments.md H1-H22, checkpoints/README.md at d6da81b, configs/train_locomotion_phase*.yaml at
# a6be8b9^). ~7.3 h of training in all (437 min: the sum of the phase times below, as measured then; most
# 1-worker runs had another run beside them). configs/locomotion_recipe.yaml is the short recipe.
# Only the lineage of the committed file: the walk (phases 1-5, 7, 8, 10, 11 = locomotion_v6.pt), the fast
# skill (13 C, 23 F, 25 I, 26 K), the slow skill (16 A, 18 B, 21) and the assembly (26). Not here: the runs
# not kept (6, 9, 12, 13 A/B, 15, 16 B, 18 A, 23 A-E/G/H, 26 I/J) and the 0-iteration assemblies 14-25.
# Each phase ends at the iteration its child started from (most runs went on: noted per phase).
# The result will not be bit-identical to the committed file (and the snapshots were chosen on
# validation for those runs, e.g. 23 F's swung 30-83 %, so the same iterations of a rebuild may be worse):
#   - phases 1-2 ran before p_slow existed; the code now draws the p_slow test's random number per episode
#     also at p_slow 0, so their episodes, and so everything after them, differ;
#   - phases 7 and 8 were --resume runs on copies of the previous run's files with new settings: here they
#     start from its output (fresh Adam state, iterations counted from 0, so other rollout seeds);
#   - phases 1-5 ran on HumanoidEnv before some of its speed-ups (rollouts equal to ~1e-12 per step; phase 3
#     was killed at 280 and resumed after one); the trainer's float sums may also differ on another CPU.
# No resume on the lineage changed the worker count (samples = iterations x workers x 1,024 in every CSV
# and checkpoint); workers 0 (one per core) of phases 1-4 was 2 then. Keys since removed from Config were at
# their defaults on this lineage (init_poses '', phase_min 1.0, slow_speed 0.3 = SLOW_SPEED; phase 21 set
# v0_free_max 1.2 = V0_FREE_MAX).
defaults:
  seed: 0
  workers: 1
  steps_per_worker: 1024
  minibatch: 256
  noise_start: 0.005
  noise_end: 0.005
phases:
  # ------------------------------------------------------------------ the walk
  # Phase 1 (5fd3332): train_locomotion_committed.yaml --iterations 547 (launched with 3000, stopped by
  # hand); 1,120,256 samples, 22.0 min.
  - name: phase1
    iterations: 547
    workers: 2
    minibatch: 512
    noise_start: 0.01            # Config's noise: 0.01 -> 0.005 over 200 iterations
    actor_lr: 1.0e-6
    speed_max: 2.5
    init_clips: [humanoid3d_walk.txt, walker/0walk_forward.txt, walker/turn_left0.txt,
                 walker/turn_left1.txt, walker/turn_right0.txt, walker/turn_right1.txt]
  # Phase 2 (47cd46c) = locomotion_v1.pt: the same config --init-from out/phase1.pt --task-lr 1e-4
  # --noise-start/-end 0.005 --critic-warmup 5, stopped by hand after 645; 1,320,960 samples, 26.9 min.
  - name: phase2
    init_from: "@phase1"
    iterations: 645
    workers: 2
    minibatch: 512
    actor_lr: 1.0e-6
    task_lr: 1.0e-4
    critic_warmup: 5
    speed_max: 2.5
    init_clips: [humanoid3d_walk.txt, walker/0walk_forward.txt, walker/turn_left0.txt,
                 walker/turn_left1.txt, walker/turn_right0.txt, walker/turn_right1.txt]
  # Phase 3 (3be2066): train_locomotion_phase3.yaml --iterations 486 from locomotion_v1.pt (killed at 280,
  # resumed with the same settings); 995,328 samples, 22.3 min.
  - name: phase3
    init_from: "@phase2"
    iterations: 486
    workers: 2
    minibatch: 512
    actor_lr: 1.0e-6
    task_lr: 1.0e-4
    critic_warmup: 5
    speed_max: 2.5
    init_clips: [humanoid3d_walk.txt, walker/0walk_forward.txt, walker/turn_left0.txt,
                 walker/turn_left1.txt, walker/turn_right0.txt, walker/turn_right1.txt]
    p_slow: 0.15
    real_paths: [demo/demo_tracks.npz, ../shared/data/eth_ucy/zara1/train/crowds_zara03_train.txt,
                 ../shared/data/eth_ucy/zara1/train/uni_examples_train.txt]
    p_real_paths: 0.25
  # Phase 4 (3be2066): train_locomotion_phase4.yaml --iterations 798 from out/locomotion_phase3.pt;
  # 1,634,304 samples, 32.3 min (a 100 s pause for a benchmark included).
  - name: phase4
    init_from: "@phase3"
    iterations: 798
    workers: 2
    minibatch: 512
    actor_lr: 1.0e-6
    task_lr: 1.0e-4
    critic_warmup: 10
    w_vel: 0.3
    speed_max: 2.5
    init_clips: [humanoid3d_walk.txt, walker/0walk_forward.txt, walker/turn_left0.txt,
                 walker/turn_left1.txt, walker/turn_right0.txt, walker/turn_right1.txt]
    p_slow: 0.15
    real_paths: [demo/demo_tracks.npz, ../shared/data/eth_ucy/zara1/train/crowds_zara03_train.txt,
                 ../shared/data/eth_ucy/zara1/train/uni_examples_train.txt]
    p_real_paths: 0.25
  # Phase 5 = run B (out/exp_b.pt, 3be2066) = locomotion_v2.pt: phase 4's config with --workers 1
  # --critic-warmup 0 --task-lr 2e-5 --minibatch 256, stopped by hand after 1,557; 1,594,368 samples,
  # 54.2 min (beside run A). Its start was out/locomotion_phase4_end.pt (untracked; per the README phase
  # 4's file after 798 iterations).
  - name: phase5
    init_from: "@phase4"
    iterations: 1557
    actor_lr: 1.0e-6
    task_lr: 2.0e-5
    critic_warmup: 0
    w_vel: 0.3
    speed_max: 2.5
    init_clips: [humanoid3d_walk.txt, walker/0walk_forward.txt, walker/turn_left0.txt,
                 walker/turn_left1.txt, walker/turn_right0.txt, walker/turn_right1.txt]
    p_slow: 0.15
    real_paths: [demo/demo_tracks.npz, ../shared/data/eth_ucy/zara1/train/crowds_zara03_train.txt,
                 ../shared/data/eth_ucy/zara1/train/uni_examples_train.txt]
    p_real_paths: 0.25
  # Phase 7 A (out/phase7_a.pt, b7179ca) = locomotion_v3.pt: train_locomotion_phase7.yaml --resume true on
  # copies of out/exp_b.pt's files, iterations 1,557 -> 3,300 (stopped by hand); 1,784,832 samples,
  # 56.8 min (beside B; 2.4 min of validation included). Here from phase 5's output: fresh Adam state,
  # iterations 0-1,742 for 1,557-3,299.
  - name: phase7
    init_from: "@phase5"
    iterations: 1743
    actor_lr: 1.0e-6
    task_lr: 2.0e-5
    critic_warmup: 0
    w_vel: 0.3
    speed_max: 2.5
    init_clips: [humanoid3d_walk.txt, walker/0walk_forward.txt, walker/turn_left0.txt,
                 walker/turn_left1.txt, walker/turn_right0.txt, walker/turn_right1.txt]
    p_slow: 0.25
    p_case_start: 0.5
    real_paths: [demo/demo_tracks.npz, ../shared/data/eth_ucy/zara1/train/crowds_zara03_train.txt,
                 ../shared/data/eth_ucy/zara1/train/uni_examples_train.txt]
    p_real_paths: 0.25
  # Phase 8 B (out/phase8_b.pt, ed91981) = locomotion_v4.pt: train_locomotion_phase8.yaml --resume true
  # --lead 3.0 on copies of out/phase7_a.pt's files, iterations 3,300 -> 4,619 (stopped by hand);
  # 1,350,656 samples, 45.6 min (beside A, ~4 min of probes included). Here from phase 7's output: fresh
  # Adam state, iterations 0-1,318 for 3,300-4,618.
  - name: phase8
    init_from: "@phase7"
    iterations: 1319
    lead: 3.0
    actor_lr: 1.0e-6
    task_lr: 2.0e-5
    critic_warmup: 0
    w_vel: 0.3
    speed_max: 2.5
    init_clips: [humanoid3d_walk.txt, walker/0walk_forward.txt, walker/turn_left0.txt,
                 walker/turn_left1.txt, walker/turn_right0.txt, walker/turn_right1.txt]
    p_slow: 0.25
    p_case_start: 0.5
    real_paths: [demo/demo_tracks.npz, ../shared/data/eth_ucy/zara1/train/crowds_zara03_train.txt,
                 ../shared/data/eth_ucy/zara1/train/uni_examples_train.txt]
    p_real_paths: 0.25
  # Phase 10 (186f6f8) = locomotion_v5.pt: train_locomotion_phase10.yaml, phase 8's policy with the leads
  # 3.5 / 1, not trained (0 iterations, ~5 s; its training keys are the config's, unused).
  - name: phase10
    init_from: "@phase8"
    iterations: 0
    lead: 3.5
    lead_cross: 1.0
    actor_lr: 1.0e-6
    task_lr: 2.0e-5
    w_vel: 0.3
    speed_max: 2.5
    init_clips: [humanoid3d_walk.txt, walker/0walk_forward.txt, walker/turn_left0.txt,
                 walker/turn_left1.txt, walker/turn_right0.txt, walker/turn_right1.txt]
    p_slow: 0.25
    p_case_start: 0.5
    real_paths: [demo/demo_tracks.npz, ../shared/data/eth_ucy/zara1/train/crowds_zara03_train.txt,
                 ../shared/data/eth_ucy/zara1/train/uni_examples_train.txt]
    p_real_paths: 0.25
  # Phase 11 (78c074c) = locomotion_v6.pt, the walk of the committed file: train_locomotion_phase11.yaml,
  # phase 10 + the stand skill (stand_radius 0.4), not trained (0 iterations, ~5 s).
  - name: phase11
    init_from: "@phase10"
    iterations: 0
    lead: 3.5
    lead_cross: 1.0
    stand_radius: 0.4
    actor_lr: 1.0e-6
    task_lr: 2.0e-5
    w_vel: 0.3
    speed_max: 2.5
    init_clips: [humanoid3d_walk.txt, walker/0walk_forward.txt, walker/turn_left0.txt,
                 walker/turn_left1.txt, walker/turn_right0.txt, walker/turn_right1.txt]
    p_slow: 0.25
    p_case_start: 0.5
    real_paths: [demo/demo_tracks.npz, ../shared/data/eth_ucy/zara1/train/crowds_zara03_train.txt,
                 ../shared/data/eth_ucy/zara1/train/uni_examples_train.txt]
    p_real_paths: 0.25
  # ------------------------------------------------------------------ the fast skill
  # Phase 13 C (out/phase13_c.pt, baa1268) = locomotion_fast_v1.pt: train_locomotion_phase13.yaml
  # --max-dist 1.0 --actor-lr 1e-5 --workers 2 from checkpoints/locomotion.pt (then phase 11's file);
  # the file is its iteration 502 (the README says "after iteration 500", copied by a watcher; the run
  # went on to 760); 1,028,096 samples, 19.2 min.
  - name: phase13c
    init_from: "@phase11"
    iterations: 502
    workers: 2
    actor_lr: 1.0e-5
    task_lr: 2.0e-5
    w_vel: 0.6
    max_dist: 1.0
    lead: 3.5
    lead_cross: 1.0
    phase_speed: 1.0
    stand_radius: 0.4
    speed_min: 1.2
    speed_max: 2.2
    p_stop: 0.0
    p_sharp: 0.05
    init_clips: [humanoid3d_walk.txt, walker/0walk_forward.txt]
    p_case_start: 0.5
    p_real_paths: 0.0
  # Phase 23 F (out/phase23_f.pt, f4343be) = locomotion_fast_v2.pt: train_locomotion_phase23.yaml
  # --minibatch 1024 --set style_clip=humanoid3d_walk.txt --set phase_speed=1.0 --exp-rate 0.2
  # --noise-start 0.03 --noise-end 0.03 from 13 C's file; iteration 2,001 copied by a watcher (the run
  # went on to 2,426); 2,049,024 samples, 54.4 min (beside other variants).
  - name: phase23f
    init_from: "@phase13c"
    iterations: 2001
    minibatch: 1024
    exp_rate: 0.2
    noise_start: 0.03
    noise_end: 0.03
    actor_lr: 1.0e-5
    task_lr: 2.0e-5
    style_clip: humanoid3d_walk.txt
    w_vel: 0.6
    max_dist: 1.0
    lead: 3.5
    lead_cross: 1.0
    phase_speed: 1.0
    stand_radius: 0.4
    speed_min: 1.4
    speed_max: 2.4
    p_stop: 0.0
    p_sharp: 0.05
    init_clips: [humanoid3d_walk.txt, walker/0walk_forward.txt]
    p_case_start: 0.5
    p_real_paths: 0.0
  # Phase 25 I (out/phase25_i.pt, f981c91) = locomotion_fast_v3.pt: 23 F's command from 23 F's file with
  # --speed-min 0.6 --speed-max 2.4 --p-sharp 0.15; iteration 377 copied by a watcher (the run went on to
  # 828); 386,048 samples, 11.0 min.
  - name: phase25i
    init_from: "@phase23f"
    iterations: 377
    minibatch: 1024
    exp_rate: 0.2
    noise_start: 0.03
    noise_end: 0.03
    actor_lr: 1.0e-5
    task_lr: 2.0e-5
    style_clip: humanoid3d_walk.txt
    w_vel: 0.6
    max_dist: 1.0
    lead: 3.5
    lead_cross: 1.0
    phase_speed: 1.0
    stand_radius: 0.4
    speed_min: 0.6
    speed_max: 2.4
    p_stop: 0.0
    p_sharp: 0.15
    init_clips: [humanoid3d_walk.txt, walker/0walk_forward.txt]
    p_case_start: 0.5
    p_real_paths: 0.0
  # Phase 26 K (out/phase26_k.pt, 615db2f) = locomotion_fast.pt: train_locomotion_phase26_fast.yaml from
  # 25 I's file, --iterations 290 --ema 0, then --resume true with ema 0.995 (stopped at 557 and resumed;
  # stopped at 1,605); iteration 1,128 (the average) copied by a watcher; 1,155,072 samples, 41.6 min
  # (beside J). ema_start 290 repeats it exactly: the average started at the weights the resume loaded.
  - name: phase26k
    init_from: "@phase25i"
    iterations: 1128
    ema: 0.995
    ema_start: 290
    minibatch: 1024
    exp_rate: 0.2
    noise_start: 0.03
    noise_end: 0.03
    actor_lr: 1.0e-5
    task_lr: 2.0e-5
    style_clip: humanoid3d_walk.txt
    w_vel: 0.6
    max_dist: 0.45
    lead: 3.5
    lead_cross: 1.0
    phase_speed: 1.0
    stand_radius: 0.4
    speed_min: 0.6
    speed_max: 2.4
    p_stop: 0.0
    p_sharp: 0.15
    init_clips: [humanoid3d_walk.txt, walker/0walk_forward.txt]
    p_case_start: 0.5
    p_real_paths: 0.0
  # ------------------------------------------------------------------ the slow skill
  # Phase 16 A (out/phase16_a.pt, cd65bc6) = locomotion_slow_v1.pt: train_locomotion_phase16.yaml from
  # locomotion_v6.pt; iteration 161 copied by a watcher (the run went on to 465); 164,864 samples, 4.7 min
  # (beside B).
  - name: phase16a
    init_from: "@phase11"
    iterations: 161
    actor_lr: 5.0e-6
    task_lr: 1.0e-5
    w_vel: 0.6
    max_dist: 1.0
    lead: 3.5
    lead_cross: 1.0
    stand_radius: 0.4
    speed_min: 0.15
    speed_max: 0.6
    p_stop: 0.0
    p_sharp: 0.0
    init_clips: [humanoid3d_walk.txt, walker/0walk_forward.txt]
    p_case_start: 1.0
    p_real_paths: 0.0
  # Phase 18 B (out/phase18_b.pt; 4c6e46a, 3671b48, e9f25db) = locomotion_slow_v3.pt at iteration 723:
  # train_locomotion_phase18.yaml --out out/phase18_b.pt --p-stop 0.15 from 16 A's file, 300 iterations,
  # then --resume true to 600 (stopped at 480), 800 and 1,200 with the same settings: one run; 723 copied
  # by a watcher (as out/phase18_b_s720.pt); 740,352 samples, 26.6 min (beside A to 480).
  - name: phase18b
    init_from: "@phase16a"
    iterations: 723
    actor_lr: 2.0e-6
    task_lr: 5.0e-6
    w_vel: 0.6
    max_dist: 1.0
    lead: 3.5
    lead_cross: 1.0
    stand_radius: 0.4
    speed_min: 0.15
    speed_max: 0.6
    p_stop: 0.15
    p_sharp: 0.0
    init_clips: [humanoid3d_walk.txt, walker/0walk_forward.txt]
    p_case_start: 1.0
    p_real_paths: 0.0
  # Phase 21 (out/phase21_a.pt, e9f25db) = locomotion_slow.pt: train_locomotion_phase21.yaml from
  # out/phase18_b_s720.pt (= locomotion_slow_v3.pt), 400 iterations (resumed to 700 afterwards); 409,600
  # samples, 19.7 min.
  - name: phase21
    init_from: "@phase18b"
    iterations: 400
    actor_lr: 2.0e-6
    task_lr: 5.0e-6
    w_vel: 0.6
    max_dist: 1.0
    lead: 3.5
    lead_cross: 1.0
    stand_radius: 0.4
    speed_min: 0.15
    speed_max: 0.6
    p_stop: 0.15
    p_sharp: 0.0
    init_clips: [humanoid3d_walk.txt, walker/0walk_forward.txt]
    p_case_start: 1.0
    p_real_paths: 0.0
    p_v0_free: 0.3               # start speeds up to V0_FREE_MAX 1.2 m/s (then v0_free_max: 1.2)
  # ------------------------------------------------------------------ the humanoid
  # Phase 26 (615db2f) = checkpoints/locomotion.pt (678a88cbc5b39337): train_locomotion_phase26.yaml,
  # phase 11's walk (locomotion_v6.pt) with 26 K's fast skill from 0.7 m/s and phase 21's slow skill below
  # 0.7 m/s, stand skill 0.4 m, leads 3.5 / 1; not trained (0 iterations, ~3 s; training keys phase 11's).
  - name: locomotion
    init_from: "@phase11"
    fast_from: "@phase26k"
    fast_speed: 0.7
    slow_from: "@phase21"
    slow_below: 0.7
    iterations: 0
    lead: 3.5
    lead_cross: 1.0
    stand_radius: 0.4
    actor_lr: 1.0e-6
    task_lr: 2.0e-5
    w_vel: 0.3
    speed_max: 2.5
    init_clips: [humanoid3d_walk.txt, walker/0walk_forward.txt, walker/turn_left0.txt,
                 walker/turn_left1.txt, walker/turn_right0.txt, walker/turn_right1.txt]
    p_slow: 0.25
    p_case_start: 0.5
    real_paths: [demo/demo_tracks.npz, ../shared/data/eth_ucy/zara1/train/crowds_zara03_train.txt,
                 ../shared/data/eth_ucy/zara1/train/uni_examples_train.txt]
    p_real_paths: 0.25
