# Generated model functions against independent references: the DAG interpreter on
# Ceres Jets (shares no code with our differentiation or the emitter), central finite
# differences, and hand-written C++ physics (reference_physics.hpp).
set(models "${PROJECT_SOURCE_DIR}/models")
rtigen_add_generated(models_pendulum_gen MODEL "${models}/pendulum.rti"
  SOURCES pendulum_model.c pendulum_model.h)
rtigen_add_generated(models_crane_gen MODEL "${models}/crane.rti" SOURCES crane_model.c crane_model.h)
rtigen_add_generated(models_vehicle_gen MODEL "${models}/vehicle.rti" SOURCES vehicle_model.c vehicle_model.h)
rtigen_add_generated(models_chain_gen MODEL "${models}/chain.rti" SOURCES chain_model.c chain_model.h)
rtigen_add_gtest(test_model_functions LABEL unit SOURCES test_model_functions.cpp
  LIBS rtigen_core Ceres::ceres models_pendulum_gen models_crane_gen models_vehicle_gen models_chain_gen)
