# Curriculum RL oracle on irreversible_path (paper scale): PPO trained at the easiest level, then adapted level by
# level up to the test level, each level from the previous level's agent; records the
# task-difficulty dataset (every episode tagged with its level).
env: {task: irreversible_path, difficulty: 0.9, observation: rgb, height: 72, width: 96}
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
levels: [0.1, 0.3, 0.5, 0.7, 0.9]
frames_per_level: [20000000, 20000000, 40000000, 40000000, 80000000]
