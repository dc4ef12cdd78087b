# CEC on Irreversible Path with the task difficulty curriculum (paper Fig. 3 "Ours (Task Difficulty)"): the maze
# preset (256/4/8/4, IMPALA CNN on rgb 3x72x96, AdamW 5e-4, 1000 warm-up steps, 100k cosine) with
# Irreversible Path's context 1600 (memory 3200) and batch 2, 7 actions (paper appendix).
# Data: the preset curricula/td_irreversible_path.yaml names (docs/curricula.md: `cec collect ppo ... --out data/irreversible_path_td`);
# paths in this file are relative to it.
#   cec train scripts/configs/train_irreversible_path_td.yaml
#   ablation: cec train scripts/configs/train_irreversible_path_td.yaml train.cross_episodic=false name=irreversible_path_td_no_cross
name: irreversible_path_td
preset: maze
data_file: curricula/td_irreversible_path.yaml
policy:
  categorical: {n_actions: 7}
  txl: {context_len: 1600, memory_size: 3200}
data:
  loader: {chunk_len: 1600, batch_size: 2}
train:
  steps: 100000
  log_every: 50
  checkpoint_every: 5000
