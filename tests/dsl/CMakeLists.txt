rtigen_add_gtest(test_dsl LABEL unit
  SOURCES test_dsl_errors.cpp test_dsl_models.cpp test_dsl_limits.cpp test_dsl_fuzz.cpp
          test_dsl_recovery.cpp
          test_dsl_named_bounds.cpp test_dsl_qp_options.cpp test_dsl_ranges.cpp
          test_dsl_tables.cpp test_dsl_terminal_bounds.cpp test_dsl_piecewise.cpp
          test_dsl_costs.cpp test_dsl_perstage.cpp test_dsl_externals.cpp test_dsl_rates.cpp
          test_dsl_algebraic.cpp test_dsl_convexify.cpp
          dsl_test_util.cpp
  LIBS rtigen_core)
