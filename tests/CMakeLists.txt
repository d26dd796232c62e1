# tests/ mirrors the source tree: tests/unit/common/config/config_loader_test.cc tests
# common/config/config_loader.cc.
cfsnav_add_test(NAME util_test LABEL unit
  SOURCES unit/common/util/status_test.cc unit/common/util/crc32_test.cc
          unit/common/util/flags_test.cc unit/common/util/logging_test.cc
  LIBS cfsnav_util)

cfsnav_add_test(NAME config_test LABEL unit
  SOURCES unit/common/config/config_loader_test.cc unit/common/config/config_override_test.cc
          unit/common/config/config_validate_test.cc unit/common/config/config_text_test.cc
          unit/common/config/cfsnav_config_main_test.cc
  LIBS cfsnav_config)
target_compile_definitions(config_test PRIVATE CFSNAV_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
add_dependencies(config_test cfsnav-config)

cfsnav_add_test(NAME nn_test LABEL unit
  SOURCES unit/common/nn/conv2d_test.cc unit/common/nn/conv_transpose2d_test.cc
          unit/common/nn/linear_test.cc unit/common/nn/layer_norm_test.cc
          unit/common/nn/adam_test.cc unit/common/nn/parameter_test.cc
  LIBS cfsnav_nn)
