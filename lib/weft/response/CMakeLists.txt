weft_module(response DEPS weft::model weft::obstacle weft::collision PRIVATE_DEPS TBB::tbb)
