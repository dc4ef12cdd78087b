# The paper's Irreversible Path protocol (§3.3, appendix) on the re-created task at 72x96 RGB: 20 runs of
# 50 test episodes at 0.9, memory kept across episodes; fixed sequencing climbs [0.1, 0.3, 0.5, 0.7]
# first (2 episodes each; auto: promote after 2 successes). mode: auto | none.
#   cec eval scripts/configs/eval_irreversible_path_paper.yaml --checkpoint runs/<your run>
# An RL oracle: policy=ppo; trained without cross-episodic attention: reset_each_episode=true.
name: eval_irreversible_path_paper
runs_dir: runs
policy: trained
# reset_each_episode left out: each policy's own rule (a CEC run keeps its memory across a run's
# episodes, a PPO agent resets its GRU state at each as trained, a baseline follows its method).
label: ""
greedy: true
env: {task: irreversible_path, observation: rgb, difficulty: 0.9}
eval:
  runs: 20
  batch: 20
  threads: 2
  seed: 12345
  sequencing: {mode: fixed, levels: [0.1, 0.3, 0.5, 0.7], test_difficulty: 0.9, test_episodes: 50, fixed_episodes: 2, auto_successes: 2}
