# Protobuf schemas: the configuration, checkpoints and persisted replay. DDS types join here as *.idl.
add_library(cfsnav_proto STATIC options.proto config.proto checkpoint.proto eval_suite.proto replay.proto
  study.proto)
protobuf_generate(TARGET cfsnav_proto IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
                  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
target_include_directories(cfsnav_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(cfsnav_proto PUBLIC protobuf::libprotobuf)
# Generated code is not ours to keep warning-clean.
target_compile_options(cfsnav_proto PRIVATE -w)

# DDS topic types, one .idl per message family, compiled by idlc.
find_package(CycloneDDS REQUIRED)
idlc_generate(TARGET cfsnav_idl FILES transitions.idl policy_broadcast.idl actor_status.idl)

# The ONNX schema as Debian ships it (libonnx-dev's onnx.proto), compiled here with the project's
# protobuf: cfsnav-export writes ModelProto with it (flight/onnx_export.h). Its generated header
# is onnx/onnx.pb.h under this directory's onnx_schema/, ahead of Debian's own copy.
find_file(CFSNAV_ONNX_PROTO onnx/onnx.proto PATHS /usr/include NO_DEFAULT_PATH REQUIRED)
get_filename_component(cfsnav_onnx_import_dir "${CFSNAV_ONNX_PROTO}" DIRECTORY)
get_filename_component(cfsnav_onnx_import_dir "${cfsnav_onnx_import_dir}" DIRECTORY)
set(cfsnav_onnx_out ${CMAKE_CURRENT_BINARY_DIR}/onnx_schema)
file(MAKE_DIRECTORY ${cfsnav_onnx_out})
add_custom_command(OUTPUT ${cfsnav_onnx_out}/onnx/onnx.pb.h ${cfsnav_onnx_out}/onnx/onnx.pb.cc
  COMMAND protobuf::protoc --cpp_out ${cfsnav_onnx_out} -I ${cfsnav_onnx_import_dir} ${CFSNAV_ONNX_PROTO}
  DEPENDS ${CFSNAV_ONNX_PROTO} protobuf::protoc
  COMMENT "Compiling Debian's ONNX schema (${CFSNAV_ONNX_PROTO})")
add_library(cfsnav_onnx_proto STATIC ${cfsnav_onnx_out}/onnx/onnx.pb.cc)
target_include_directories(cfsnav_onnx_proto BEFORE PUBLIC ${cfsnav_onnx_out})
target_link_libraries(cfsnav_onnx_proto PUBLIC protobuf::libprotobuf)
target_compile_options(cfsnav_onnx_proto PRIVATE -w)
