# CEC on Watermaze with the learning progress curriculum (paper Fig. 3 "Ours (Learning Progress)"): the maze
# preset (256/4/8/4, IMPALA CNN on rgb 3x72x96, AdamW 5e-4, 1000 warm-up steps, 100k cosine) with
# Watermaze's context 500 (memory 1000) and batch 4, 15 actions (paper appendix and release).
# Data: the preset curricula/lp_watermaze.yaml names (docs/curricula.md: `cec collect ppo ... --out data/watermaze_lp`);
# paths in this file are relative to it.
#   cec train scripts/configs/train_watermaze_lp.yaml
#   ablation: cec train scripts/configs/train_watermaze_lp.yaml train.cross_episodic=false name=watermaze_lp_no_cross
name: watermaze_lp
preset: maze
data_file: curricula/lp_watermaze.yaml
policy:
  categorical: {n_actions: 15}
  txl: {context_len: 500, memory_size: 1000}
data:
  loader: {chunk_len: 500, batch_size: 4}
train:
  steps: 100000
  log_every: 50
  checkpoint_every: 5000
