# BC-RNN (robomimic's RNN_GMM) on Can (docs/baselines.md), low-dim observations, on the same
# demonstrations CEC's expertise curriculum reads (the training split of the worse, okay and
# better operators; the levels only order CEC's sequences and are all loaded here).
# Data: data/robomimic/can/mh/low_dim.hdf5 (robomimic's MH file, or ours):
#   cec collect demos can --out data/robomimic/can/mh/low_dim.hdf5
#   cec train scripts/configs/train_bc_rnn_can.yaml
#   cec eval scripts/configs/eval_can.yaml --all-checkpoints --checkpoint runs/bc_rnn_can
# CPU scale (docs/baselines.md): the paper's algorithm settings, smaller networks, fewer steps.
name: bc_rnn_can
method: bc_rnn
data_file: curricula/expertise_can.yaml
data:
  curriculum: {sources: [can/mh/low_dim.hdf5]}
  loader: {obs_keys: [robot0_eef_pos, robot0_eef_quat, robot0_gripper_qpos, object]}
train:
  steps: 15000
  seed: 0
  log_every: 100
  checkpoint_every: 2500
bc_rnn:
  observations:
    - {key: robot0_eef_pos, shape: [3], dtype: float32}
    - {key: robot0_eef_quat, shape: [4], dtype: float32}
    - {key: robot0_gripper_qpos, shape: [2], dtype: float32}
    - {key: object, shape: [14], dtype: float32}
  rnn_hidden: 128      # paper 400 (low-dim)
  rnn_layers: 2
  seq_len: 10
  gmm_modes: 5
  lr: 1.0e-4
  batch: 100
