gmi_module(NAME align
  SOURCES root.cpp facing.cpp pose_distance.cpp dtw.cpp contacts.cpp align.cpp foot_lock.cpp
  DEPS gmi::motion)
