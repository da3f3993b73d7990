add_executable(bench_fsi bench_fsi.cpp)
target_link_libraries(bench_fsi PRIVATE fsi_fluid)
