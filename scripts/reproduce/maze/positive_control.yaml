# The positive control of cross-episodic memory (docs/science.md): every episode of a test run is
# played on ONE maze (same walls, goal and spawn pose: env.world_episodes 0), the view is occluded
# (the goal is hidden until the ego camera sees it), and the training data is the exploring
# demonstrator, which explores until it has seen the goal and remembers it across a world's
# episodes. A policy that attends to earlier episodes can learn to go straight to the goal after
# the first episode; one that cannot must explore every episode. Ours (LP) must beat its ablation
# by a wide margin here, or something in data, training or evaluation is broken.
# 1,000 worlds and 1,200 training steps: at the quickstart's 200 worlds and 400 steps the models
# do not yet read the earlier episodes even teacher-forced (docs/science.md).
# Run: build/cec quickstart scripts/reproduce/maze/positive_control.yaml
# With a demonstration prompt (each test run opened by one demonstrator episode, not scored),
# reusing the trained runs: copy the folder, then add eval.prompt_episodes=1 (docs/science.md).
title: "Positive control: one maze per test run, occluded view"
out: runs/positive_control
lp_source: explorer
env:
  task: goal_maze
  observation: symbolic
  symbolic_view: occluded
  horizon: 60
  action_repeat: 3
  world_episodes: 0
test_difficulty: 4
explorer:
  worlds: 1000
  episodes_per_world: 9
  noise_start: 0.0
  noise_end: 0.0
lp_sequence_episodes: 9
methods: [lp, lp_no_cross, lp_no_cross_kept, lp_wiped]
seeds: [0, 1, 2]
train:
  steps: 1200
  total_steps: 1200
