weft_module(farm DEPS weft::scene weft::cache nlohmann_json::nlohmann_json)
