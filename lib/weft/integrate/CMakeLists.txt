weft_module(integrate DEPS weft::model TBB::tbb)
