gmi_module(NAME motion SOURCES skeleton.cpp motion.cpp bvh_io.cpp DEPS gmi::bvh gmi::math)
