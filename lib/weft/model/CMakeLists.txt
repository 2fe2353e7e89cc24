weft_module(model DEPS weft::core weft::scene TBB::tbb)
