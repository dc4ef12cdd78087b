# robomimic's protocol on our Can (envs/manip, MuJoCo): 10 runs x 5 episodes, horizon 500, the
# GMM head's low-noise evaluation, memory carried across the episodes of each run (CEC); success
# is the plain success rate of each run, mean +- std over runs (docs/evaluation.md).
#   cec eval scripts/configs/eval_can.yaml --checkpoint runs/can_mh                 # newest
#   cec eval scripts/configs/eval_can.yaml --checkpoint runs/can_mh --all-checkpoints
#   cec eval scripts/configs/eval_can.yaml --checkpoint runs/can_mh --video can.mp4
# The ablation trained without cross-episodic attention: reset_each_episode=true.
# A policy with cameras: manip.cameras=true (the run's observation keys must match the env's).
name: eval_can
runs_dir: runs
policy: trained
# reset_each_episode left out: each policy's own rule (a CEC run keeps its memory across a run's
# episodes, a PPO agent resets its GRU state at each as trained, a baseline follows its method).
label: ""
greedy: true
suite: manip
manip: {task: can, horizon: 500, cameras: false, image_size: 84}
eval:
  runs: 10
  batch: 10
  threads: 1
  seed: 12345
  sequencing: {mode: none, test_episodes: 5}
video_size: 256
video_episodes: 3
video_fps: 20
