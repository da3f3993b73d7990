# Issue 9, "Nothing lost": checksums, disk-full reporting, checkpoint manifests and restarts from
# damaged checkpoints.
if(NOT TARGET fsi_coupler)
  return()
endif()
add_executable(test_durable_files test_durable_files.cpp)
target_link_libraries(test_durable_files PRIVATE fsi_coupler fsi_common GTest::gtest_main)
gtest_discover_tests(test_durable_files
  TEST_PREFIX "durability."
  PROPERTIES LABELS "unit" TIMEOUT 60
  DISCOVERY_TIMEOUT 30)

# Whole runs through the launcher: restarts from damaged checkpoints, and a full disk (a tiny
# tmpfs as the output directory; skipped, exit 77, where mounting is impossible).
foreach(case damaged_checkpoint disk_full)
  add_test(NAME integration_durability_${case}
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/${case}.py --root ${CMAKE_SOURCE_DIR}
            --bin ${CMAKE_BINARY_DIR}/bin --work ${CMAKE_CURRENT_BINARY_DIR}/${case})
  set_tests_properties(integration_durability_${case} PROPERTIES LABELS "integration" TIMEOUT 400
    RUN_SERIAL TRUE SKIP_RETURN_CODE 77)
endforeach()
