# Evaluation of the positive control (docs/science.md; scripts/reproduce/maze/positive_control.yaml):
# goal maze at 4 rooms, occluded symbolic view, horizon 60 decisions of 3 steps, every episode of a
# run on ONE maze (world_episodes 0), 20 runs of 100 test episodes, no difficulty sequencing. The
# same evaluation the maze runner performs for its rows (its seed is 12345 + 1000 * training seed).
#   cec eval scripts/configs/eval_positive_control.yaml --checkpoint runs/positive_control/seed_0/cec_lp
# The ablation as trained: reset_each_episode=true. DAgger's data (scripts/reproduce/dagger.sh):
#   --record STORE eval.runs=1000 eval.sequencing.test_episodes=9 eval.seed=900000
name: eval_positive_control
runs_dir: runs
policy: trained
reset_each_episode: false
label: ""
greedy: true
env: {task: goal_maze, observation: symbolic, symbolic_view: occluded, horizon: 60, action_repeat: 3,
      difficulty: 4, world_episodes: 0}
eval:
  runs: 20
  batch: 20
  threads: 2
  seed: 12345
  sequencing: {mode: none, test_difficulty: 4, test_episodes: 100}
