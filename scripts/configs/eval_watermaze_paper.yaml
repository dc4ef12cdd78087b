# The paper's Watermaze protocol (§3.3, appendix) on the re-created task at 72x96 RGB: 20 runs of
# 100 test episodes at 580, memory kept across episodes; fixed sequencing climbs [150, 300, 450]
# first (3 episodes each; auto: promote after 3 successes). mode: auto | none.
#   cec eval scripts/configs/eval_watermaze_paper.yaml --checkpoint runs/<your run>
# An RL oracle: policy=ppo; trained without cross-episodic attention: reset_each_episode=true.
name: eval_watermaze_paper
runs_dir: runs
policy: trained
# reset_each_episode left out: each policy's own rule (a CEC run keeps its memory across a run's
# episodes, a PPO agent resets its GRU state at each as trained, a baseline follows its method).
label: ""
greedy: true
env: {task: watermaze, observation: rgb, difficulty: 580}
eval:
  runs: 20
  batch: 20
  threads: 2
  seed: 12345
  sequencing: {mode: fixed, levels: [150, 300, 450], test_difficulty: 580, test_episodes: 100, fixed_episodes: 3, auto_successes: 3}
