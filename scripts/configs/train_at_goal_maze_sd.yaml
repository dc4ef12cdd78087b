# Agentic Transformer (docs/baselines.md) on the quickstart's goal maze, single-difficulty data (4 rooms, learning progress, as Ours (LP)),
# at CPU scale: the quickstart's width (64, 2 layers, 4 heads, symbolic encoder 16/32), the
# paper's optimiser (AdamW 5e-4, warm-up, cosine, clip 0.5) on a 2,000-step horizon.
#   cec quickstart                                   # writes runs/quickstart/seed_0/ppo_{lp,td}
#   cec train scripts/configs/train_at_goal_maze_sd.yaml
#   cec eval scripts/configs/eval_goal_maze_cpu.yaml eval.sequencing.mode=none --checkpoint runs/at_goal_maze_sd
name: at_goal_maze_sd
method: at
data_file: curricula/quickstart_sd.yaml
train:
  steps: 2000
  seed: 0
  log_every: 50
  checkpoint_every: 500
at:
  batch_size: 2
  model:
    observations: [{key: symbolic, shape: [4, 9, 9], dtype: uint8}]
    encoder: symbolic
    symbolic: {channels: [16, 32]}
    n_actions: 7
    width: 64
    layers: 2
    heads: 4
    max_ep_len: 256
    n_positions: 1280
  optim: {lr: 5.0e-4, warmup_steps: 100, total_steps: 2000}
  episodes_min: 1
  episodes_max: 4
  timesteps: chain      # the release: timesteps run over the whole chain
  eval_context_episodes: 3
  mode: release         # the release's evaluation (docs/baselines.md; corrected: train/test mismatches removed)
