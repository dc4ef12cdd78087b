# PPO RL oracle on watermaze at paper scale: 72x96 RGB, IMPALA CNN, GRU 256, test level (580).
env: {task: watermaze, difficulty: 580, observation: rgb, height: 72, width: 96, horizon: 300}
total_frames: 200000000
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
seed: 0
checkpoint_every: 20
