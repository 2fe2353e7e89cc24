weft_module(sim DEPS weft::integrate weft::failsafe weft::cache TBB::tbb)
