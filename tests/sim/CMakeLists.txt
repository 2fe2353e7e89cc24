weft_test(sim)
