gmi_module(NAME bvh SOURCES document.cpp parse.cpp write.cpp DEPS gmi::core Eigen3::Eigen)
