weft_test(scene)
