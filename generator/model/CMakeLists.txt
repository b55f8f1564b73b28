# The model (states, controls, parameters, equations as a DAG) that elaboration builds
# and every later stage reads.
target_sources(rtigen_core PRIVATE model.cpp)
