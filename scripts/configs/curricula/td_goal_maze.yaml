# Task-difficulty curriculum (paper §2.3, appendix Table "Experiment details on DMLab tasks"),
# granularity "fine": rooms 5 -> 10 -> 15, 100 episodes per level, one C in [1, 5] per sequence.
# Data: the episode store(s) written by `cec collect ppo` for curriculum PPO on goal_maze (every
# difficulty in one store, or one store per difficulty matching the glob); each level keeps
# episodes evenly spaced over its whole recording at that difficulty (the adapting agent's early,
# weaker episodes included), in learning order; one C per sequence for every level, C consecutive
# picks per level from a uniform start (the release's layout). `cec collect ppo
# scripts/configs/ppo_goal_maze_curriculum_cpu.yaml --out data/goal_maze_td` writes the run folder the
# glob matches (data_dir is relative to this file: the checkout's data/). Elsewhere:
# `cec train ... data.curriculum.data_dir=DIR`.
curriculum:
  name: td_goal_maze
  data_dir: ../../../data
  sources: [goal_maze_td*]
  levels:
    - name: goal_maze difficulty 5
      task: goal_maze
      difficulties: [5]
      order: stage
      pick: even
      count: 100
    - name: goal_maze difficulty 10
      task: goal_maze
      difficulties: [10]
      order: stage
      pick: even
      count: 100
    - name: goal_maze difficulty 15
      task: goal_maze
      difficulties: [15]
      order: stage
      pick: even
      count: 100
loader:
  chunk_len: 500
  batch_size: 4
  c_min: 1
  c_max: 5
  shared_c: true
  consecutive: true
