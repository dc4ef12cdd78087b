# Single-difficulty data (DT-SD, AT-SD; the paper's "SD" = CEC's learning-progress data) from the
# quickstart's PPO agent at the test level (4 rooms) of training seed 0: 300 of its episodes evenly
# spaced over its learning, the episodes the quickstart's "Ours (LP)" row trains on, as one level
# (SD has one difficulty). Data: `cec quickstart` output; override data.curriculum.data_dir=DIR for
# another folder or seed (runs/quickstart/seed_<s>).
curriculum:
  name: quickstart_sd
  data_dir: ../../../runs/quickstart/seed_0
  levels:
    - name: goal_maze difficulty 4 learning progress
      sources: [ppo_lp/episodes]
      task: goal_maze
      difficulties: [4]
      order: stage
      pick: even
      count: 300
loader:
  obs_keys: [symbolic]
