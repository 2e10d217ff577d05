# Includes include_cycle_a.yaml, which includes this file.
include:
  - include_cycle_a.yaml
