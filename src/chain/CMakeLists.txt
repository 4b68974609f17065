# gmi::chain: footstep chains of a gait model (the paper's Fig. 1), on the runtime Model and
# Synthesizer, align's facing frame and foot locking, the metrics module for its report, and
# plot for its picture.
gmi_module(NAME chain SOURCES chain.cpp DEPS gmi::interp gmi::metrics gmi::plot)
