# fsi_proto: the generated C++ of proto/fsi/v1/*.proto (include as "fsi/v1/control.pb.h").
file(GLOB fsi_proto_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fsi/v1/*.proto)
add_library(fsi_proto STATIC ${fsi_proto_files})
target_link_libraries(fsi_proto PUBLIC protobuf::libprotobuf)
target_include_directories(fsi_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
set_target_properties(fsi_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)
# Generated code is not ours to keep warning-free.
target_compile_options(fsi_proto PRIVATE -w)
protobuf_generate(TARGET fsi_proto LANGUAGE cpp
  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
