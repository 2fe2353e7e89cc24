weft_test(integrate)
