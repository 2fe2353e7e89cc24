weft_test(collide)
target_link_libraries(test_collide PRIVATE TBB::tbb)
target_link_libraries(test_collide PRIVATE nlohmann_json::nlohmann_json)
