# configs/htp_eth_ucy.yaml trained faster on a CPU (issue 34 item 1; benchmarks/bench_htp.py): the
# training step's forward pass in bfloat16 (weights, Adam, losses and validation stay fp32), 4x the
# batch and 2x the learning rate (square-root scaling; lr 2e-3, linear scaling, tied on zara1's
# validation minADE, 0.1949 vs 0.1951, and stopped 7 epochs later).
# Same model, data and early stopping; `bash run_tables.sh eth_ucy_bf16` compares it with the fp32 runs.
obs_len: 8
pred_len: 12
heads: 20
loss: min
use_pose: false
epochs: 50            # at most: trained until validation minADE has not improved for `patience` epochs
patience: 4
precision: bf16
batch: 512
lr: 1.0e-3
