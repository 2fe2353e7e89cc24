weft_module(proximity DEPS weft::core PRIVATE_DEPS TBB::tbb)
