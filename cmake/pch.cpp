// The translation unit that builds a precompiled header (cmake/GmiModule.cmake): empty, the
// header list is the target's.
