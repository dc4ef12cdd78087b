# Watermaze at the reproduction scripts' CPU scale (scripts/reproduce/maze/watermaze_cpu.yaml: symbolic
# view, action repeat 3, horizon 100): 20 runs of 20 test episodes at 580, memory kept across
# episodes; fixed sequencing climbs [150, 300, 450] first. mode: auto | none.
#   cec eval scripts/configs/eval_watermaze_cpu.yaml --checkpoint runs/<your run>
# An RL oracle: policy=ppo; trained without cross-episodic attention: reset_each_episode=true.
name: eval_watermaze_cpu
runs_dir: runs
policy: trained
# reset_each_episode left out: each policy's own rule (a CEC run keeps its memory across a run's
# episodes, a PPO agent resets its GRU state at each as trained, a baseline follows its method).
label: ""
greedy: true
env: {task: watermaze, observation: symbolic, horizon: 100, action_repeat: 3, difficulty: 580}
eval:
  runs: 20
  batch: 20
  threads: 2
  seed: 12345
  sequencing: {mode: fixed, levels: [150, 300, 450], test_difficulty: 580, test_episodes: 20, fixed_episodes: 3, auto_successes: 3}
