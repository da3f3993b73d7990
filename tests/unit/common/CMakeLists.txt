add_executable(test_common test_config.cpp test_output.cpp)
target_link_libraries(test_common PRIVATE fsi_common GTest::gtest_main)
gtest_discover_tests(test_common PROPERTIES LABELS unit TIMEOUT 60)
