# Takes its trajectory from a fragment with a zero speed: the error must name the fragment.
include:
  - ../../../scenarios/vehicles/y6_default.yaml
  - ../../../scenarios/controllers/paper_gains.yaml
  - fragments/bad_trajectory.yaml
name: includes_bad_trajectory
