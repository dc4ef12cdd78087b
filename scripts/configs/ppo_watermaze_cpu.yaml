# PPO RL oracle on watermaze at CPU scale: symbolic ego view, trained at the test level (580).
# `cec collect ppo scripts/configs/ppo_watermaze_cpu.yaml --out data/watermaze_lp` records the data the
# learning-progress preset curricula/lp_watermaze.yaml reads (without --out: runs/ppo_watermaze_cpu; docs/ppo.md).
env: {task: watermaze, difficulty: 580, observation: symbolic, symbolic_size: 9, horizon: 300}
total_frames: 20000000
num_envs: 32
env_threads: 2
rollout: 128
bptt: 32
epochs: 4
minibatches: 4
lr: 0.0003
gamma: 0.99
lambda: 0.95
clip: 0.2
value_clip: 0.2
entropy_coef: 0.01
reward_shaping: true
hidden: 128
symbolic: {channels: [32, 64], out_dim: 128}
seed: 0
checkpoint_every: 20
