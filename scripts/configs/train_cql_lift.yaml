# CQL (robomimic's variant: SAC actor, Lagrange) on Lift (docs/baselines.md), low-dim observations, on the same
# demonstrations CEC's expertise curriculum reads (the training split of the worse, okay and
# better operators; the levels only order CEC's sequences and are all loaded here).
# Data: data/robomimic/lift/mh/low_dim.hdf5 (robomimic's MH file, or ours):
#   cec collect demos lift --out data/robomimic/lift/mh/low_dim.hdf5
#   cec train scripts/configs/train_cql_lift.yaml
#   cec eval scripts/configs/eval_lift.yaml --all-checkpoints --checkpoint runs/cql_lift
# CPU scale (docs/baselines.md): the paper's algorithm settings, smaller networks, fewer steps.
name: cql_lift
method: cql
data_file: curricula/expertise_lift.yaml
data:
  curriculum: {sources: [lift/mh/low_dim.hdf5]}
  loader: {obs_keys: [robot0_eef_pos, robot0_eef_quat, robot0_gripper_qpos, object]}
train:
  steps: 5000
  seed: 0
  log_every: 100
  checkpoint_every: 1000
cql:
  observations:
    - {key: robot0_eef_pos, shape: [3], dtype: float32}
    - {key: robot0_eef_quat, shape: [4], dtype: float32}
    - {key: robot0_gripper_qpos, shape: [2], dtype: float32}
    - {key: object, shape: [10], dtype: float32}
  actor_layers: [300, 400]
  critic_layers: [300, 400]
  lr_actor: 3.0e-4
  lr_critic: 1.0e-3
  batch: 256                  # paper (low-dim) 1024
