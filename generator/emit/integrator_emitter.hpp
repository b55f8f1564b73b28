#pragma once
// Emits the shooting integrator (one interval with sensitivities, and the
// multiple-shooting call over N intervals) as C89: the kernels irk_*.c and
// linalg_lu.c, copied with the unit's prefix, behind the sizes and the Butcher
// tableau (scaled by the step length) fixed at generation time.
//
// Two uses:
//  - the standalone unit DIR/<m>_integrator.{h,c} beside <m>_model.{h,c}
//    (write_integrator_unit), with external linkage;
//  - inside another unit (the RTI solver) with that unit's prefix and static linkage
//    (emit_integrator): put `types` in the solver header (the workspace struct can be a
//    member of the solver struct) and `definitions` in its .c file after the model
//    functions <prefix>_f / <prefix>_f_jac.
#include <string>
#include <vector>

#include "emit/integrator_options.hpp"
#include "model/model.hpp"
#include "symbolic/sparsity.hpp"

namespace rtigen::emit {

// The sizes the integrator needs of a model.
struct IntegratorDims {
  std::string name;  // the model's name
  int nx = 0, nu = 0, np = 0;
  // States no component of f depends on (a time or distance counter, an accumulated
  // cost): the implicit methods leave them out of the Newton system and integrate them
  // explicitly from the others' stages. Increasing indices.
  std::vector<int> quadrature;
  // Structural patterns of df/dx (nx x nx), df/du, df/dp: the sensitivity products are
  // emitted for them (emit/sensitivity_products); rows == 0: taken as dense.
  sym::Sparsity jx, ju, jp;
};
IntegratorDims integrator_dims(const model::Model& m);

struct IntegratorNaming {
  std::string prefix;        // of the integrator's symbols: <prefix>_integrate, ...
  std::string model_prefix;  // of the model's: <model_prefix>_f, _f_jac, _real, _int
  bool static_linkage = false;     // static functions (embedding in another unit)
  bool single_interval_api = true; // emit <prefix>_integrate / _integrate_sens
  bool status_string = true;       // emit <prefix>_integrator_status_string
  bool shift_api = true;           // emit <prefix>_integrator_ms_shift
  bool warm_copy = false;          // emit the static <prefix>_integrator_copy_warm
  bool shared_scratch = false;     // the intervals' memories without scratch: the embedding
                                   // unit passes one per thread (RTI_IRK_SHARED_SCRATCH)
  bool numeric_constants = true;   // emit <PREFIX>_INF, _LU_EPS, ... (c_numeric_constants);
                                   // false: the embedding unit has them
  // emit <prefix>_integrate_ms and _integrator_ms_set_threads; an embedding unit that
  // runs the intervals inside its own parallel region calls <prefix>_irk_interval
  // on each ws->iv[k] instead
  bool horizon_api = true;
};

struct EmittedIntegrator {
  // For a header: the sizes (<PREFIX>_IRK_*), the status enum, the workspace structs
  // <prefix>_integrator (one interval) and <prefix>_integrator_ms (N intervals), and,
  // with external linkage, the prototypes. Needs <model_prefix>_real/_int declared.
  std::string types;
  // For the .c file: the tableau, the LU kernel, the step kernel and the public calls.
  // Needs `types` and the model functions declared before it.
  std::string definitions;
  IntegratorCost cost_sens;   // one interval with sensitivities
  IntegratorCost cost_plain;  // one interval without
  std::vector<std::string> functions;  // the public (prefixed) function names
};

// Throws std::invalid_argument for bad options (validate) or an empty prefix.
EmittedIntegrator emit_integrator(const IntegratorDims& d, const IntegratorOptions& o,
                                  const IntegratorNaming& naming);

// One string with types and definitions, for a unit that embeds the integrator
// (static linkage, the unit's prefix for both integrator and model symbols).
std::string integrator_c_text(const model::Model& m, const IntegratorOptions& o,
                              const std::string& prefix);

struct IntegratorUnitReport {
  std::vector<std::string> files;  // paths written
  IntegratorOptions options;
  IntegratorCost cost_sens, cost_plain;
  std::vector<std::string> functions;
  std::string json() const;  // the report as a JSON object (for report.json)
};

// The standalone unit in memory: <m>_integrator.h (includes "<m>_model.h") and
// <m>_integrator.c, with the report (for a pipeline that writes files only when
// everything succeeded). report.files holds the file names.
struct IntegratorUnit {
  struct File { std::string name, text; };
  std::vector<File> files;
  IntegratorUnitReport report;
};
IntegratorUnit emit_integrator_unit(const model::Model& m, const IntegratorOptions& o,
                                    long f_ops = 0, long f_jac_ops = 0);
IntegratorUnit emit_integrator_unit(const IntegratorDims& d, const IntegratorOptions& o,
                                    const std::string& prefix, long f_ops = 0,
                                    long f_jac_ops = 0);

// Writes DIR/<m>_integrator.h and DIR/<m>_integrator.c (emit_integrator_unit); the
// report's files are then the paths written.
// f_ops / f_jac_ops: the model functions' operation counts, for the totals (0: unknown).
IntegratorUnitReport write_integrator_unit(const model::Model& m, const IntegratorOptions& o,
                                           const std::string& dir, long f_ops = 0,
                                           long f_jac_ops = 0);
// The same from sizes alone, with the integrator's own prefix (tests build many
// variants of one model: prefix "pend_gl2_s4", model prefix "pend").
IntegratorUnitReport write_integrator_unit(const IntegratorDims& d, const IntegratorOptions& o,
                                           const std::string& dir, const std::string& prefix,
                                           long f_ops = 0, long f_jac_ops = 0);

}  // namespace rtigen::emit
