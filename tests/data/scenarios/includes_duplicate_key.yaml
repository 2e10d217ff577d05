# includes_duplicate_key.yaml: one fault (see tests/test_scenario.cpp).
include: [ok_base.yaml, fragments/duplicate_key.yaml]
name: includes_duplicate_key
