weft_test(farm)
