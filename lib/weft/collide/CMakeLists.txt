weft_module(collide DEPS weft::core PRIVATE_DEPS nlohmann_json::nlohmann_json TBB::tbb)
