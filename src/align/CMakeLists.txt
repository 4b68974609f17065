gmi_module(NAME align
  SOURCES root.cpp pose_distance.cpp dtw.cpp contacts.cpp align.cpp
  DEPS gmi::motion)
