weft_module(character DEPS weft::core PRIVATE_DEPS assimp::assimp TBB::tbb)
