gmi_module(NAME align
  SOURCES root.cpp facing.cpp pose_distance.cpp dtw.cpp contacts.cpp align.cpp
  DEPS gmi::motion)
