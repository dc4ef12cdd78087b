# Evaluation of a CEC run on the quickstart's goal maze (symbolic view, action repeat 3, horizon 60,
# test level 4 rooms after 3 episodes each at 2 and 3 rooms) with the memory carried across the
# 20 test episodes of each of 20 runs (docs/evaluation.md).
#   cec eval scripts/configs/eval_goal_maze_cpu.yaml --checkpoint runs/quickstart/seed_0/cec_td
# Baselines trained without cross-episodic attention: reset_each_episode=true. An RL oracle:
#   cec eval scripts/configs/eval_goal_maze_cpu.yaml policy=ppo --checkpoint runs/quickstart/seed_0/ppo_lp
# Sampled instead of argmax actions (a diagnostic; the tables are greedy): greedy=false.
name: eval_goal_maze_cpu
runs_dir: runs
policy: trained
# reset_each_episode left out: each policy's own rule (a CEC run keeps its memory across a run's
# episodes, a PPO agent resets its GRU state at each as trained, a baseline follows its method).
label: ""
greedy: true
env: {task: goal_maze, observation: symbolic, horizon: 60, action_repeat: 3, difficulty: 4}
eval:
  runs: 20
  batch: 20
  threads: 2
  seed: 12345
  sequencing: {mode: fixed, levels: [2, 3], test_difficulty: 4, test_episodes: 20, fixed_episodes: 3}
