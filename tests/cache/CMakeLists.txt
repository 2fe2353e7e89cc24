weft_test(cache)
