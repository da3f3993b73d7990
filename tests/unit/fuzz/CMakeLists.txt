# Bounded fuzzing (issue 9): the control plane's envelope decoding and the scene loader, 1e5
# random and mutated inputs each in < 60 s of CPU time (the program checks; measured 0.3 s and
# 5 s; the wall-clock timeout allows for a loaded machine). Also built under the asan preset:
#   cmake --preset asan && cmake --build build/asan --target fsi_fuzz
#   build/asan/tests/unit/fuzz/fsi_fuzz envelope 100000 1
add_executable(fsi_fuzz fuzz_inputs.cpp)
target_link_libraries(fsi_fuzz PRIVATE fsi_common fsi_fluid)
file(GLOB fuzz_seed_scenes ${PROJECT_SOURCE_DIR}/configs/*.toml ${PROJECT_SOURCE_DIR}/configs/verification/*.toml)
add_test(NAME fuzz_envelope COMMAND fsi_fuzz envelope 100000 1)
add_test(NAME fuzz_scene COMMAND fsi_fuzz scene 100000 2 ${fuzz_seed_scenes})
set_tests_properties(fuzz_envelope fuzz_scene PROPERTIES LABELS "unit" TIMEOUT 120
                     WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
