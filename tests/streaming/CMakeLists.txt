# The streaming extractor (data/) against the offline one on synthetic PSI trees (synth/): a
# cross-layer test, since synth links data.
curbside_add_test(NAME streaming_parity_tests LABEL golden
  SOURCES streaming_parity_test.cpp
  LIBS curbside::data curbside::synth)
# The same tree streamed at 10 Hz (every 3rd frame, resampled onto the 30 fps grid).
curbside_add_test(NAME streaming_rate_tests LABEL unit
  SOURCES streaming_rate_test.cpp
  LIBS curbside::data curbside::synth)
# The observations a producer sends, through the IDL and the service's translation, featurise
# exactly as the frames themselves (the producer and the service side of curbside/observations).
curbside_add_test(NAME streaming_roundtrip_tests LABEL unit
  SOURCES observation_roundtrip_test.cpp
  LIBS curbside::client curbside::service curbside::dds curbside::synth)
