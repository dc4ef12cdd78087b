# Learning-progress curriculum (paper §2.3, appendix Table "Experiment details on DMLab tasks"):
# 300 episodes of one PPO run at the test difficulty, evenly spaced over its learning stages, split
# by stage into 9 consecutive levels; one episode per level gives 9 episodes per sequence.
# Data: the episode store written by `cec collect ppo` at 20 (override curriculum.data_dir=...).
curriculum:
  name: lp_goal_maze
  data_dir: data
  sources: [goal_maze_lp]
  levels:
    - name: goal_maze learning progress
      task: goal_maze
      difficulties: [20]
      order: stage
      pick: even
      count: 300
      split: 9
loader:
  chunk_len: 500
  batch_size: 4
  c_min: 1
  c_max: 1
  shared_c: false
  consecutive: false
