weft_test(character)
# The tests re-import files through assimp to build expected poses, and vary the thread count with TBB.
target_link_libraries(test_character PRIVATE assimp::assimp TBB::tbb)
