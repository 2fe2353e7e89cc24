weft_test(obstacle)
# The concurrency tests drive the queries from tbb::parallel_for.
target_link_libraries(test_obstacle PRIVATE TBB::tbb)

# Benchmark of the OpenVDB distance fields: not a test, not built by default (scripts/bench_part.sh sdf builds it).
add_executable(bench_sdf EXCLUDE_FROM_ALL bench/bench_sdf.cpp)
target_link_libraries(bench_sdf PRIVATE weft::obstacle TBB::tbb)
target_include_directories(bench_sdf PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
