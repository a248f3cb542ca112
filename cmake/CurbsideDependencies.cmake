# Every external dependency is found here, once. docs/building.md says which Debian package
# provides each and why it is used.
find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(OpenSSL REQUIRED)           # SHA-256 of model weights
find_package(CLI11 2.1 REQUIRED)
find_program(FASTDDSGEN fastddsgen REQUIRED)
# cpp-httplib (curbsided's optional /metrics and /healthz): Debian ships it as a shared library
# whose pkg-config file carries the feature macros the library was built with.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
if(CURBSIDE_BUILD_TRAINING)
  # XGBoost (baselines/: the gradient-boosted-trees reference learner; built with the trainer, so
  # the serving-only build does not need it). Debian's libxgboost-dev
  # ships the C API header and the shared library but no CMake package or pkg-config file.
  find_path(XGBOOST_INCLUDE_DIR xgboost/c_api.h)
  find_library(XGBOOST_LIBRARY xgboost)
  if(NOT XGBOOST_INCLUDE_DIR OR NOT XGBOOST_LIBRARY)
    message(FATAL_ERROR "XGBoost not found (xgboost/c_api.h and libxgboost): install Debian's libxgboost-dev "
                        "(scripts/debian-packages.txt; docs/building.md says why it is needed)")
  endif()
  add_library(Curbside::XGBoost UNKNOWN IMPORTED)
  set_target_properties(Curbside::XGBoost PROPERTIES IMPORTED_LOCATION "${XGBOOST_LIBRARY}"
                                                     INTERFACE_INCLUDE_DIRECTORIES "${XGBOOST_INCLUDE_DIR}")
endif()

if(CURBSIDE_BUILD_TESTS)
  find_package(GTest REQUIRED)
  find_package(CycloneDDS 0.10 REQUIRED)  # tests/foreign: a DDS participant that is not ours
endif()
if(CURBSIDE_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
if(CURBSIDE_BUILD_TRAINING)
  find_package(Torch REQUIRED)
endif()
# OpenCV draws the visualiser's figures and the training report's plots; a serving-only build
# (CURBSIDE_BUILD_TRAINING=OFF, CURBSIDE_BUILD_VIZ=OFF) needs neither OpenCV nor LibTorch.
if(CURBSIDE_BUILD_VIZ OR CURBSIDE_BUILD_TRAINING)
  find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs videoio)
endif()
