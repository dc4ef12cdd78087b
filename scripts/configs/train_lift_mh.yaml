# CEC on Lift with the Multi-Human expertise curriculum (paper Table 3): the manipulation preset
# (400/2/8/4, context 200, memory 400, ResNet-18 + spatial softmax per camera, GMM head with 5
# modes, AdamW 1e-4 without warm-up, cosine over 20k steps to 1e-5, batch 1).
# Data: data/robomimic/lift/mh/image.hdf5 (robomimic's layout) or a `cec collect demos` file.
#   cec train scripts/configs/train_lift_mh.yaml
name: lift_mh
preset: manip
data_file: scripts/configs/curricula/expertise_lift.yaml
train:
  steps: 20000
  log_every: 20
  checkpoint_every: 1000
