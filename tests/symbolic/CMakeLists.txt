rtigen_add_gtest(test_symbolic LABEL unit
  SOURCES test_graph.cpp test_derivative.cpp test_c_number.cpp
  LIBS rtigen_core Ceres::ceres)
