gmi_module(NAME core SOURCES error.cpp io.cpp progress.cpp charconv.cpp)
