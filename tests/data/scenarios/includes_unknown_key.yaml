# includes_unknown_key.yaml: one fault (see tests/test_scenario.cpp).
include: [ok_base.yaml, fragments/unknown_key.yaml]
name: includes_unknown_key
