# Parity of the LibTorch module (model/trainer) and the Eigen engine (model/) through the bundle.
if(CURBSIDE_BUILD_TRAINING)
  curbside_add_test(NAME parity_tests LABEL unit
    SOURCES parity_test.cpp
    LIBS curbside::trainer curbside::model)
endif()
