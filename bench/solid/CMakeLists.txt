add_executable(bench_solid bench_solid.cpp)
target_link_libraries(bench_solid PRIVATE fsi_solid)
