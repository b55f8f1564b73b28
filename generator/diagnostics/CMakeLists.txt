# Source locations, the one error type with its compiler-style rendering, the list of
# errors a recovering stage collects and the "did you mean" suggestions: the
# layer every stage (dsl, model, ocp, emit) reports through.
target_sources(rtigen_core PRIVATE diagnostics.cpp error_list.cpp suggest.cpp)
