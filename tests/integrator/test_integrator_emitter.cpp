// The integrator emitter itself: tableaus, option checks, prefixing, determinism,
// static linkage for embedding, operation counts.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "dsl/frontend.hpp"
#include "emit/integrator_emitter.hpp"

using namespace rtigen::emit;

TEST(IntegratorEmitter, TableausAreConsistent) {
  for (auto m : {IntegratorMethod::GaussLegendre1, IntegratorMethod::GaussLegendre2,
                 IntegratorMethod::RadauIIA3, IntegratorMethod::RK4}) {
    const ButcherTableau t = butcher_tableau(m);
    double sb = 0, sbc = 0;
    for (int i = 0; i < t.stages; ++i) {
      double row = 0;
      for (int j = 0; j < t.stages; ++j) row += t.A[i * t.stages + j];
      EXPECT_NEAR(row, t.c[i], 1e-15) << integrator_method_name(m);  // c = A 1
      sb += t.b[i];
      sbc += t.b[i] * t.c[i];
    }
    EXPECT_NEAR(sb, 1.0, 1e-15);   // order 1 condition
    EXPECT_NEAR(sbc, 0.5, 1e-15);  // order 2 condition
    EXPECT_EQ(parse_integrator_method(integrator_method_name(m)), m);
  }
  EXPECT_FALSE(parse_integrator_method("gl3"));
}

TEST(IntegratorEmitter, RejectsBadOptions) {
  IntegratorOptions o;
  o.steps = 0;
  EXPECT_THROW(validate(o), std::invalid_argument);
  o = IntegratorOptions{};
  o.newton = 0;
  EXPECT_THROW(validate(o), std::invalid_argument);
  o.method = IntegratorMethod::RK4;
  EXPECT_NO_THROW(validate(o));
  o = IntegratorOptions{};
  o.interval_length = -1;
  EXPECT_THROW(validate(o), std::invalid_argument);
  o.interval_length = NAN;
  EXPECT_THROW(validate(o), std::invalid_argument);
  o = IntegratorOptions{};
  o.intervals = 0;
  EXPECT_THROW(validate(o), std::invalid_argument);
  EXPECT_THROW(emit_integrator_unit(IntegratorDims{"m", 0, 1, 0}, IntegratorOptions{}, "m"),
               std::invalid_argument);
}

TEST(IntegratorEmitter, PrefixedDeterministicAndEmbeddable) {
  IntegratorOptions o;
  o.method = IntegratorMethod::GaussLegendre2;
  const IntegratorDims d{"veh", 15, 6, 2};
  const IntegratorUnit a = emit_integrator_unit(d, o, "veh"), b = emit_integrator_unit(d, o, "veh");
  ASSERT_EQ(a.files.size(), 2u);
  EXPECT_EQ(a.files[0].name, "veh_integrator.h");
  for (std::size_t i = 0; i < a.files.size(); ++i) {
    EXPECT_EQ(a.files[i].text, b.files[i].text);  // same input, same bytes
    EXPECT_EQ(a.files[i].text.find("rti_"), std::string::npos);
    EXPECT_EQ(a.files[i].text.find("RTI_"), std::string::npos);
    EXPECT_EQ(a.files[i].text.find("#include \"rti"), std::string::npos);
  }
  EXPECT_NE(a.files[0].text.find("veh_integrate_sens("), std::string::npos);
  EXPECT_NE(a.files[0].text.find("#include \"veh_model.h\""), std::string::npos);

  IntegratorNaming nm;
  nm.prefix = nm.model_prefix = "veh_nmpc";
  nm.static_linkage = true;
  nm.single_interval_api = false;
  const EmittedIntegrator e = emit_integrator(d, o, nm);
  EXPECT_NE(e.types.find("#define VEH_NMPC_IRK_API static"), std::string::npos);
  EXPECT_NE(e.types.find("} veh_nmpc_integrator_ms;"), std::string::npos);
  EXPECT_NE(e.definitions.find("#define VEH_NMPC_IRK_F_JAC veh_nmpc_f_jac"), std::string::npos);
  EXPECT_EQ(e.types.find("typedef veh_nmpc_real"), std::string::npos);  // the unit has it
}

TEST(IntegratorEmitter, OperationCounts) {
  IntegratorOptions o;
  o.method = IntegratorMethod::GaussLegendre2;
  o.steps = 2;
  o.newton = 2;
  const IntegratorCost c = integrator_cost(o, 15, 6, 2, true, 391, 2867);
  // warm call with LU reuse: one factorisation per step (at the converged stages)
  EXPECT_EQ(c.lu_factorizations, 2);
  EXPECT_EQ(c.f_jac_calls, 4);   // 2 stages x 2 steps, for the sensitivities
  EXPECT_EQ(c.f_calls, 8);       // 2 stages x 2 Newton iterations x 2 steps
  EXPECT_EQ(c.model_ops, 8 * 391 + 4 * 2867);
  o.method = IntegratorMethod::RK4;
  const IntegratorCost r = integrator_cost(o, 15, 6, 2, false);
  EXPECT_EQ(r.f_calls, 8);
  EXPECT_EQ(r.lu_factorizations, 0);
}

// The quadrature states come from the model: those no component of f depends on (here
// the accumulated z, and in the paper's vehicle its time t); the others stay in the
// Newton system, and bad lists are refused.
TEST(IntegratorEmitter, FindsTheQuadratureStatesOfAModel) {
  using namespace rtigen;
  const dsl::Program p = dsl::parse_string(
      "model q\n  state x, v, z\n  control a\n  der x = v\n  der v = a - x\n  der z = x^2 + a^2\nend\n",
      "q.rti");
  const emit::IntegratorDims d = emit::integrator_dims(p.models[0]);
  EXPECT_EQ(d.quadrature, std::vector<int>({2}));
  const dsl::Program veh = dsl::parse_file(std::string(RTIGEN_SOURCE_DIR) + "/models/vehicle.rti");
  EXPECT_EQ(emit::integrator_dims(veh.models[0]).quadrature, std::vector<int>({14}));
  // emitted: the Newton system of 2 states and z explicitly
  const emit::EmittedIntegrator e = emit::emit_integrator(d, emit::IntegratorOptions{}, {"q", "q"});
  EXPECT_NE(e.types.find("#define Q_IRK_ND 2"), std::string::npos);
  EXPECT_NE(e.definitions.find("q_irk_quad[1] = {2}"), std::string::npos);
  emit::IntegratorDims bad = d;
  bad.quadrature = {2, 1};
  EXPECT_THROW(emit::emit_integrator(bad, emit::IntegratorOptions{}, {"q", "q"}), std::invalid_argument);
  bad.quadrature = {0, 1, 2};
  EXPECT_THROW(emit::emit_integrator(bad, emit::IntegratorOptions{}, {"q", "q"}), std::invalid_argument);
}
