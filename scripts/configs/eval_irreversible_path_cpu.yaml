# Irreversible Path at the reproduction scripts' CPU scale (scripts/reproduce/maze/irreversible_path_cpu.yaml: symbolic
# view, action repeat 3, horizon 200): 20 runs of 20 test episodes at 0.9, memory kept across
# episodes; fixed sequencing climbs [0.1, 0.3, 0.5, 0.7] first. mode: auto | none.
#   cec eval scripts/configs/eval_irreversible_path_cpu.yaml --checkpoint runs/<your run>
# An RL oracle: policy=ppo; trained without cross-episodic attention: reset_each_episode=true.
name: eval_irreversible_path_cpu
runs_dir: runs
policy: trained
# reset_each_episode left out: each policy's own rule (a CEC run keeps its memory across a run's
# episodes, a PPO agent resets its GRU state at each as trained, a baseline follows its method).
label: ""
greedy: true
env: {task: irreversible_path, observation: symbolic, horizon: 200, action_repeat: 3, difficulty: 0.9}
eval:
  runs: 20
  batch: 20
  threads: 2
  seed: 12345
  sequencing: {mode: fixed, levels: [0.1, 0.3, 0.5, 0.7], test_difficulty: 0.9, test_episodes: 20, fixed_episodes: 2, auto_successes: 2}
