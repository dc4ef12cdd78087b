# CEC on Goal Maze with the task-difficulty curriculum (paper Table 1 "Ours (Task Difficulty)"):
# the maze preset (256/4/8/4, context 500, memory 1000, IMPALA CNN on rgb 3x72x96, 16-dim previous
# action, AdamW 5e-4 with 1000 warm-up steps and a 100k cosine, batch 4).
# Data: `cec collect ppo scripts/configs/ppo_goal_maze_curriculum_cpu.yaml --out data/goal_maze_td`
# (paths in this file are relative to it; docs/curricula.md).
#   cec train scripts/configs/train_goal_maze_td.yaml
#   ablation "w/o cross-episodic attention":
#   cec train scripts/configs/train_goal_maze_td.yaml train.cross_episodic=false name=goal_maze_td_no_cross
name: goal_maze_td
preset: maze
data_file: curricula/td_goal_maze.yaml
policy:
  categorical: {n_actions: 7}
train:
  steps: 100000
  log_every: 50
  checkpoint_every: 5000
