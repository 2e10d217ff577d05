# include_cycle_b.yaml includes this file back: the include that closes the cycle is located.
include: [include_cycle_b.yaml]
name: cycle
