weft_module(sim DEPS weft::integrate weft::response weft::cache weft::obstacle weft::collide TBB::tbb)
