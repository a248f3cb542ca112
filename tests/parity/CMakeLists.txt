# Parity of the LibTorch module (train) and the Eigen engine (model/) through the bundle,
# and the end-to-end quick training run on the tiny synthetic preset.
if(CURBSIDE_BUILD_TRAINING)
  curbside_add_test(NAME parity_tests LABEL training
    SOURCES parity_test.cpp
    LIBS curbside::train curbside::model)
  curbside_add_test(NAME train_tiny_tests LABEL training TIMEOUT 180
    SOURCES train_tiny_test.cpp
    LIBS curbside::data curbside::eval curbside::model
    DEPENDS curbside-synth curbside-data curbside-train)
endif()
