weft_module(core DEPS Eigen3::Eigen)
