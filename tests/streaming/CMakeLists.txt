# The streaming extractor (data/) against the offline one on synthetic PSI trees (synth/): a
# cross-layer test, since synth links data.
curbside_add_test(NAME streaming_parity_tests LABEL golden
  SOURCES streaming_parity_test.cpp
  LIBS curbside::data curbside::synth)
