# Smoke run of the trainer on generated curricular sequences (no dataset needed): a tiny policy
# learns to find each sequence's hidden goal action from its earlier episodes. Seconds on a CPU.
#   cec train scripts/configs/train_synthetic.yaml
#   cec train scripts/configs/train_synthetic.yaml train.cross_episodic=false name=synthetic_no_cross
name: synthetic
source: synthetic
synthetic:
  batch_size: 4
  chunk_len: 16
  num_chunks: 3
  levels: 3
  episodes_min: 1
  episodes_max: 3
  episode_len_min: 4
  episode_len_max: 8
  obs_key: state
  obs_dim: 4
  num_actions: 4
  seed: 0
policy:
  observations:
    - {key: state, shape: [4], dtype: float32}
  use_prev_action: true
  prev_action: {dim: 8}
  txl: {hidden: 32, layers: 2, heads: 4, pointwise_ratio: 4, context_len: 16, memory_size: 32}
  head: categorical
  categorical: {n_actions: 4, hidden: 32, layers: 3}
train:
  lr: 3.0e-3
  warmup_steps: 20
  warmup_from: 1.0e-5
  total_steps: 300
  min_lr: 1.0e-5
  grad_clip: 0.5
  log_every: 10
  checkpoint_every: 100
  seed: 0
