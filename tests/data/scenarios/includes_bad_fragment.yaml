# Includes a wind fragment with a bad gust: the error must name the fragment.
include: [ok_base.yaml, fragments/bad_gust.yaml]
name: includes_bad_fragment
