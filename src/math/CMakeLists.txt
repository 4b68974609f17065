gmi_module(NAME math SOURCES rotation.cpp DEPS gmi::core Eigen3::Eigen)
