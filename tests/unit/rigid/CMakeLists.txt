add_executable(test_rigid_unit test_rigid.cpp)
target_link_libraries(test_rigid_unit PRIVATE fsi_rigid GTest::gtest_main)
add_test(NAME rigid_unit COMMAND test_rigid_unit)
set_tests_properties(rigid_unit PROPERTIES LABELS "unit" TIMEOUT 60)
