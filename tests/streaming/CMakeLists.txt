# The streaming extractor (data/) against the offline one on synthetic PSI trees (synth/): a
# cross-layer test, since synth links data.
curbside_add_test(NAME streaming_parity_tests LABEL golden
  SOURCES streaming_parity_test.cpp
  LIBS curbside::data curbside::synth)
# The same tree streamed at 10 Hz (every 3rd frame, resampled onto the 30 fps grid).
curbside_add_test(NAME streaming_rate_tests LABEL unit
  SOURCES streaming_rate_test.cpp
  LIBS curbside::data curbside::synth)
