# CEC on Watermaze with the task difficulty curriculum (paper Fig. 3 "Ours (Task Difficulty)"): the maze
# preset (256/4/8/4, IMPALA CNN on rgb 3x72x96, AdamW 5e-4, 1000 warm-up steps, 100k cosine) with
# Watermaze's context 500 (memory 1000) and batch 4, 15 actions (paper appendix and release).
# Data: the preset curricula/td_watermaze.yaml names (docs/curricula.md: `cec collect ppo ... --out data/watermaze_td`);
# paths in this file are relative to it.
#   cec train scripts/configs/train_watermaze_td.yaml
#   ablation: cec train scripts/configs/train_watermaze_td.yaml train.cross_episodic=false name=watermaze_td_no_cross
name: watermaze_td
preset: maze
data_file: curricula/td_watermaze.yaml
policy:
  categorical: {n_actions: 15}
  txl: {context_len: 500, memory_size: 1000}
data:
  loader: {chunk_len: 500, batch_size: 4}
train:
  steps: 100000
  log_every: 50
  checkpoint_every: 5000
