weft_test(obstacle)
