weft_module(obstacle DEPS weft::core weft::scene)
