# Experiment (not the committed checkpoints; labelled by locomotion_v6.pt as before issue 33): the jagged-path LocoVal plus hard negatives mined
# from EmLoco predictors trained against the previous LocoVal (their train-split heads, labelled by
# rollouts of the same humanoid): the hard-negative loop of `bash run_tables.sh demo_exploit`,
# which passes --hard-cases (one file per round so far) and --out-dir out/locoval_hard<round>.
real_paths: [demo/demo_tracks.npz, ../shared/data/eth_ucy/zara1/train/crowds_zara03_train.txt,
             ../shared/data/eth_ucy/zara1/train/uni_examples_train.txt]
poses: out/demo_poses_filtered.npz
eth_ucy: ../shared/data/eth_ucy
p_jagged: 0.2
cache: out/locoval_pairs_jagged.npz
hard_cases: [out/exp_hard/hard_r1.npz]
out_dir: out/locoval_hard1
# labelled by the humanoid of the committed LocoVals (locomotion_v6.pt = phase 11; locomotion_v2.pt until 2026-12-15)
policy: checkpoints/locomotion_v6.pt
