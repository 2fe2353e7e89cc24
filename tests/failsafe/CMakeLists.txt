weft_test(failsafe)
target_link_libraries(test_failsafe PRIVATE TBB::tbb)
