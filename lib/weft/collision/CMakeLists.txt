weft_module(collision DEPS weft::proximity PRIVATE_DEPS nlohmann_json::nlohmann_json)
