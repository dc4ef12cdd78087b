# Mixed-difficulty data (DT-MD, AT-MD; the paper's "MD" = CEC's task-difficulty data) from the
# quickstart's curriculum PPO agent of training seed 0: 100 episodes evenly spaced over its whole
# recording at 2 and at 3 rooms, the episodes the quickstart's "Ours (TD)" row trains on (release
# layout). Data: `cec quickstart` (or scripts/run.sh) output; override data.curriculum.data_dir=DIR
# (`cec train`) for another quickstart folder or seed (runs/quickstart/seed_<s>).
curriculum:
  name: quickstart_md
  data_dir: ../../../runs/quickstart/seed_0
  levels:
    - name: goal_maze difficulty 2
      sources: [ppo_td/episodes]
      task: goal_maze
      difficulties: [2]
      order: stage
      pick: even
      count: 100
    - name: goal_maze difficulty 3
      sources: [ppo_td/episodes]
      task: goal_maze
      difficulties: [3]
      order: stage
      pick: even
      count: 100
loader:
  obs_keys: [symbolic]
