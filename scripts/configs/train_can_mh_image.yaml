# CEC on Can with both 84x84 cameras and the Multi-Human expertise curriculum (paper Table 2 / 3):
# the manipulation preset (400/2/8/4, context 200, memory 400, ResNet-18 + spatial softmax per
# camera on agentview_image and robot0_eye_in_hand_image, plus robot0_eef_pos, robot0_eef_quat,
# robot0_gripper_qpos; GMM head with 5 modes, AdamW 1e-4 without warm-up, cosine over 20k steps to
# 1e-5, batch 1). The paper's scale; the results measured on this 2-core CPU are of the low-dim
# config (docs/manipulation.md).
# Data: robomimic's layout, data/robomimic/can/mh/image.hdf5 (the real MH file, or ours):
#   cec collect demos can --images --out data/robomimic/can/mh/image.hdf5
#   cec train scripts/configs/train_can_mh_image.yaml
#   cec eval scripts/configs/eval_can.yaml manip.cameras=true --checkpoint runs/can_mh_image
name: can_mh_image
preset: manip
data_file: curricula/expertise_can.yaml
train:
  steps: 20000
  log_every: 20
  checkpoint_every: 1000
