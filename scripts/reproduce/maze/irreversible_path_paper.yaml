# Irreversible Path at the paper's scale (§3.3 and the appendix's DMLab table): 72x96 RGB through
# the IMPALA CNN, Transformer-XL 256/4/8, context 1600, PPO source agents at 200M frames (the
# curriculum agent 40M per train level, 80M at the test level), 400 learning-progress
# episodes in 8 levels, 100 task-difficulty episodes per level with C in [1, 3], 100k
# updates, 20 runs x 50 test episodes. Days of compute on a GPU machine; on this 2-core CPU
# it does not finish (docs/reproducing.md). Run by `cec experiment FILE out=DIR`.
title: "Reproduction (paper scale): Irreversible Path"
env: {task: irreversible_path, observation: rgb, height: 72, width: 96, horizon: 600, action_repeat: 1}
test_difficulty: 0.9
train_levels: [0.1, 0.3, 0.5, 0.7]
lp_frames: 200000000
td_frames_per_level: 40000000
lp_episodes: 400
lp_sequence_episodes: 8
td_episodes_per_level: 100
td_c_max: 3
bc_episodes: 300
policy:
  encoder: impala
  observations: [{key: rgb, shape: [3, 72, 96], dtype: uint8}]
  txl: {hidden: 256, layers: 4, heads: 8, context_len: 1600, memory_size: 3200}
  categorical: {hidden: 128}
loader: {chunk_len: 1600, max_chunks: 4, batch_size: 2, threads: 2, holdout: 0.1}
train: {lr: 5.0e-4, warmup_steps: 1000, total_steps: 100000, steps: 100000, checkpoint_every: 5000, log_every: 50}
ppo:
  num_envs: 64
  env_threads: 2
  rollout: 128
  bptt: 32
  epochs: 4
  minibatches: 8
  lr: 0.0003
  gamma: 0.99
  lambda: 0.95
  clip: 0.2
  value_clip: 0.2
  entropy_coef: 0.003
  reward_shaping: true
  hidden: 256
  impala: {channels: [16, 32, 32], blocks: 1, out_dim: 256}
  checkpoint_every: 20
imitation_parallel: 1
eval:
  runs: 20
  batch: 20
  threads: 2
  sequencing: {test_episodes: 50, fixed_episodes: 2, auto_successes: 2}
methods: [all]
dt_config: ../../configs/train_dt_goal_maze_md.yaml
at_config: ../../configs/train_at_irreversible_path_md.yaml
