# curbside::data — PSI reader, official evaluation, feature streams, synthetic scenes (issue 3).
add_subdirectory(synth)
