# Agentic Transformer (docs/baselines.md) on Irreversible Path, mixed-difficulty data (difficulty
# 0.1 / 0.3 / 0.5 / 0.7, as Ours (TD)), with the release's Irreversible Path settings (its
# `*/at_*.yaml`): chains of 1 to 3 episodes (Goal Maze and Watermaze: 1 to 4), batch 1 (there: 2),
# a test cache of the last 2 episodes (there: 3). Width and optimiser as train_at_goal_maze_md.yaml
# (the quickstart's 64 / 2 layers / 4 heads, symbolic encoder 16/32; AdamW 5e-4, warm-up, cosine,
# clip 0.5, 2,000 steps). The reproduction scripts' Irreversible Path runs take AT from here
# (scripts/reproduce/maze/irreversible_path_*.yaml: at_config), for MD and SD alike.
# Sequence capacity (max_ep_len, n_positions) for 3 episodes of the reproduction scripts' 200-step
# horizon, as measured there (docs/reproducing.md); episodes at the task's default horizon (600
# steps, what ppo_irreversible_path_curriculum_cpu.yaml records) need at.model.max_ep_len=1800
# at.model.n_positions=9000 (training stops naming the key otherwise).
# Data: curricula/td_irreversible_path.yaml (its header says how to collect it); paths here are
# relative to this file.
#   cec train scripts/configs/train_at_irreversible_path_md.yaml
#   cec eval scripts/configs/eval_irreversible_path_cpu.yaml eval.sequencing.mode=none --checkpoint runs/at_irreversible_path_md
name: at_irreversible_path_md
method: at
data_file: curricula/td_irreversible_path.yaml
train:
  steps: 2000
  seed: 0
  log_every: 50
  checkpoint_every: 500
at:
  batch_size: 1
  model:
    observations: [{key: symbolic, shape: [4, 9, 9], dtype: uint8}]
    encoder: symbolic
    symbolic: {channels: [16, 32]}
    n_actions: 7
    width: 64
    layers: 2
    heads: 4
    max_ep_len: 600
    n_positions: 3000
  optim: {lr: 5.0e-4, warmup_steps: 100, total_steps: 2000}
  episodes_min: 1
  episodes_max: 3
  timesteps: chain      # the release: timesteps run over the whole chain
  eval_context_episodes: 2
  mode: release         # the release's evaluation (docs/baselines.md; corrected: train/test mismatches removed)
