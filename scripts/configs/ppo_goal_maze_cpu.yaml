# PPO RL oracle on Goal Maze at CPU scale: symbolic ego view, trained at the test level (20 rooms).
# `cec collect ppo scripts/configs/ppo_goal_maze_cpu.yaml --out data/goal_maze_lp` records the data the
# learning-progress preset curricula/lp_goal_maze.yaml reads (without --out: runs/ppo_goal_maze_cpu; docs/ppo.md).
env: {task: goal_maze, difficulty: 20, observation: symbolic, symbolic_size: 9, horizon: 900}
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
