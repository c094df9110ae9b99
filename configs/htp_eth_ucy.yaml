# ETH/UCY, trajectory only (no poses), 8 observed + 12 predicted frames at 2.5 fps, 20 heads with
# the minimum-over-heads loss (the seed's setting for its Table 14 predictors). Data: one
# leave-one-scene-out folder, e.g. --data ../shared/data/eth_ucy/zara1 (train/val/test inside).
obs_len: 8
pred_len: 12
heads: 20
loss: min
use_pose: false
epochs: 50            # at most: trained until validation minADE has not improved for `patience` epochs
patience: 4
batch: 128
lr: 5.0e-4
