weft_module(obstacle DEPS weft::core weft::scene weft::model PRIVATE_DEPS OpenVDB::openvdb)
