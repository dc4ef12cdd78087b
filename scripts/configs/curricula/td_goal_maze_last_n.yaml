# The EARLIER last-N layout of the task-difficulty curriculum, kept for comparison with the release
# layout of td_goal_maze.yaml: the last 100 episodes (by stage) at rooms 5 -> 10 -> 15, a fresh C in
# [1, 5] per level and C distinct random episodes of the level.
# Data: the episode store(s) written by `cec collect ppo` for curriculum PPO on goal_maze (every
# difficulty in one store, or one store per difficulty matching the glob); each level keeps the
# last episodes (the adapted agent) at its difficulty. `cec collect ppo
# scripts/configs/ppo_goal_maze_curriculum_cpu.yaml --out data/goal_maze_td` writes the run folder the
# glob matches (data_dir is relative to this file: the checkout's data/). Elsewhere:
# `cec train ... data.curriculum.data_dir=DIR`.
curriculum:
  name: td_goal_maze_last_n
  data_dir: ../../../data
  sources: [goal_maze_td*]
  levels:
    - name: goal_maze difficulty 5
      task: goal_maze
      difficulties: [5]
      order: stage
      pick: last
      count: 100
    - name: goal_maze difficulty 10
      task: goal_maze
      difficulties: [10]
      order: stage
      pick: last
      count: 100
    - name: goal_maze difficulty 15
      task: goal_maze
      difficulties: [15]
      order: stage
      pick: last
      count: 100
loader:
  chunk_len: 500
  batch_size: 4
  c_min: 1
  c_max: 5
  shared_c: false
  consecutive: false
