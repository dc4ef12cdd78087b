# The EARLIER stage-bin layout of the learning-progress curriculum, kept for comparison with the
# release layout of lp_goal_maze.yaml: the 300 evenly spaced episodes split by stage into 9
# consecutive levels and one random episode drawn per level, so every sequence runs from the
# worst stage to the best (an empty memory always goes with the earliest stage).
# Data: `cec collect ppo scripts/configs/ppo_goal_maze_cpu.yaml --out data/goal_maze_lp` (PPO at the test
# level 20; the source goal_maze_lp is that run folder, data_dir the checkout's data/; the
# relative data_dir is relative to this file). Elsewhere: `cec train ... data.curriculum.data_dir=DIR`.
curriculum:
  name: lp_goal_maze_stage_bins
  data_dir: ../../../data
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
