weft_module(failsafe DEPS weft::response PRIVATE_DEPS TBB::tbb)
