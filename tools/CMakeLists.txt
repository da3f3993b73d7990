# fsi-config-doc: docs/config-reference.md from every program's schema.
if(TARGET fsi_fluid AND TARGET fsi_solid AND TARGET fsi_coupler)
  add_executable(fsi-config-doc ${CMAKE_CURRENT_SOURCE_DIR}/config_doc/main.cpp
    ${CMAKE_SOURCE_DIR}/oscillator/app/oscillator_schema.cpp)
  target_include_directories(fsi-config-doc PRIVATE ${CMAKE_SOURCE_DIR}/oscillator/app)
  target_link_libraries(fsi-config-doc PRIVATE fsi_coupler fsi_fluid fsi_solid fsi_oscillator)
endif()
if(TARGET fsi-config-doc)
  # The committed reference must be what the schemas say (regenerate with ./fsi docs).
  add_test(NAME config_reference_up_to_date
    COMMAND sh -c "$<TARGET_FILE:fsi-config-doc> | diff -u ${CMAKE_SOURCE_DIR}/docs/config-reference.md -")
  set_tests_properties(config_reference_up_to_date PROPERTIES LABELS unit TIMEOUT 30)
endif()
# Preloaded by ./fsi run: wildcard binds of a single-host run go to loopback (docs/sockets.md).
add_library(fsi_loopback_bind SHARED ${CMAKE_CURRENT_SOURCE_DIR}/loopback_bind/loopback_bind.cpp)
target_link_libraries(fsi_loopback_bind PRIVATE ${CMAKE_DL_LIBS})
set_target_properties(fsi_loopback_bind PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
