weft_test(sim)
target_link_libraries(test_sim PRIVATE nlohmann_json::nlohmann_json)
