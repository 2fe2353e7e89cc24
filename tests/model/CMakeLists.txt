weft_test(model)
