weft_test(proximity)
# A setup check asks the collision stage whether a path meets a triangle.
target_link_libraries(test_proximity PRIVATE weft::collision TBB::tbb)
