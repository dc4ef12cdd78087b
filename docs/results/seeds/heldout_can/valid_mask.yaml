# `cec checkpoint loss RUN --data THIS_FILE`: the run's expertise levels on the demonstrations the
# dataset's `valid` mask holds out (never trained on: the runs train on `train`); the run's
# data_dir, sources and loader settings are kept.
curriculum:
  levels:
    - {name: worse, filter_keys: [worse, valid]}
    - {name: okay, filter_keys: [okay, valid]}
    - {name: better, filter_keys: [better, valid]}
