weft_test(cache)
# Some tests build foreign HDF5 files and inspect storage properties through the HDF5 C API.
if(TARGET test_cache)
  target_link_libraries(test_cache PRIVATE hdf5::hdf5)
endif()
