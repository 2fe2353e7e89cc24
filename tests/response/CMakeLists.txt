weft_test(response)
