# Source locations and the one error type with its compiler-style rendering: the
# layer every stage (dsl, model, ocp, emit) reports through.
target_sources(rtigen_core PRIVATE diagnostics.cpp)
