weft_module(sim DEPS weft::integrate weft::response weft::cache weft::obstacle TBB::tbb)
