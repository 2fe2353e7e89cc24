weft_module(cache DEPS weft::core nlohmann_json::nlohmann_json PRIVATE_DEPS hdf5::hdf5)
