weft_module(scene DEPS weft::core nlohmann_json::nlohmann_json PRIVATE_DEPS assimp::assimp)
