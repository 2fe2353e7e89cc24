weft_module(farm DEPS weft::sim weft::scene weft::cache nlohmann_json::nlohmann_json)
