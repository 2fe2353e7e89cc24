weft_module(obstacle DEPS weft::core weft::scene PRIVATE_DEPS OpenVDB::openvdb)
