# Decision Transformer (docs/baselines.md) on the quickstart's goal maze, single-difficulty data (4 rooms, learning progress, as Ours (LP)),
# at CPU scale: the quickstart's width (64, 2 layers, 4 heads, symbolic encoder 16/32), the
# paper's optimiser (AdamW 5e-4, warm-up, cosine, clip 0.5) on a 2,000-step horizon.
#   cec quickstart                                   # writes runs/quickstart/seed_0/ppo_{lp,td}
#   cec train scripts/configs/train_dt_goal_maze_sd.yaml
#   cec eval scripts/configs/eval_goal_maze_cpu.yaml eval.sequencing.mode=none --checkpoint runs/dt_goal_maze_sd
name: dt_goal_maze_sd
method: dt
data_file: curricula/quickstart_sd.yaml
train:
  steps: 2000
  seed: 0
  log_every: 50
  checkpoint_every: 500
dt:
  batch_size: 16
  model:
    observations: [{key: symbolic, shape: [4, 9, 9], dtype: uint8}]
    encoder: symbolic
    symbolic: {channels: [16, 32]}
    n_actions: 7
    width: 64
    layers: 2
    heads: 4
    max_ep_len: 64
    n_positions: 256
  optim: {lr: 5.0e-4, warmup_steps: 100, total_steps: 2000}
  mode: release         # the release's evaluation: constant target return (corrected: decremented)
