# As valid_mask.yaml with the expertise order reversed (better -> okay -> worse): does a model's
# prediction depend on the order its training sequences had?
curriculum:
  levels:
    - {name: better, filter_keys: [better, valid]}
    - {name: okay, filter_keys: [okay, valid]}
    - {name: worse, filter_keys: [worse, valid]}
