weft_test(collision)
target_link_libraries(test_collision PRIVATE nlohmann_json::nlohmann_json)

# Benchmark of the cloth-cloth broad and narrow phase: not a test, not built by default (scripts/bench_part.sh collide builds it).
add_executable(bench_collide EXCLUDE_FROM_ALL bench/bench_collide.cpp)
target_link_libraries(bench_collide PRIVATE weft::collision TBB::tbb)
