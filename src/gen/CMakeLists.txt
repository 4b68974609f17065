# gmi::gen: the procedural example families (the reaching family of the paper's section 5.1), with
# their ground truth. Below eval (eval and the tests of interp use it; it never uses eval).
gmi_module(NAME gen SOURCES body.cpp noise.cpp plan.cpp reach.cpp measure.cpp family.cpp carry.cpp
  DEPS gmi::motion gmi::interp)
