# The paper's Goal Maze protocol (§3.3, appendix) on the re-created maze at 72x96 RGB: 20 runs of 100
# test episodes at 20 rooms, memory kept across episodes; fixed sequencing climbs 5 -> 10 -> 15
# rooms first (3 episodes each). Use mode: auto for auto sequencing, none for the test level only.
#   cec eval scripts/configs/eval_goal_maze_paper.yaml --checkpoint runs/<your run>
name: eval_goal_maze_paper
runs_dir: runs
policy: trained
# reset_each_episode left out: each policy's own rule (a CEC run keeps its memory across a run's
# episodes, a PPO agent resets its GRU state at each as trained, a baseline follows its method).
label: ""
env: {task: goal_maze, observation: rgb, difficulty: 20}
eval:
  runs: 20
  batch: 20
  threads: 2
  seed: 12345
  sequencing: {mode: fixed, levels: [5, 10, 15], test_difficulty: 20, test_episodes: 100, fixed_episodes: 3}
