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
idlc_generate(TARGET cfsnav_idl FILES transitions.idl policy.idl actor_status.idl)
