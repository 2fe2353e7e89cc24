weft_module(scene DEPS weft::core weft::character nlohmann_json::nlohmann_json PRIVATE_DEPS assimp::assimp)
