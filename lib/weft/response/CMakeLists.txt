weft_module(response DEPS weft::model weft::obstacle)
