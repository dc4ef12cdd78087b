# Curriculum RL oracle on irreversible_path (cpu scale): PPO trained at the easiest level, then adapted level by
# level up to the test level, each level from the previous level's agent; records the
# task-difficulty dataset (every episode tagged with its level).
# `cec collect ppo scripts/configs/ppo_irreversible_path_curriculum_cpu.yaml --out data/irreversible_path_td` records the data
# the task-difficulty presets curricula/td_irreversible_path*.yaml read.
env: {task: irreversible_path, difficulty: 0.9, observation: symbolic, symbolic_size: 9}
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
levels: [0.1, 0.3, 0.5, 0.7, 0.9]
frames_per_level: [2000000, 2000000, 4000000, 4000000, 8000000]
