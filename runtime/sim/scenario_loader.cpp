// Reading a scenario file with toml++: every key is looked up through a TableReader that
// knows its table's name and remembers which keys it used, so that a missing, ill-typed or
// unknown key is reported as "FILE:LINE: [table] key: what is wrong".
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <toml++/toml.h>

#include "scenario.hpp"
#include "scenario_base.hpp"
#include "scenario_overrides.hpp"

namespace rtigen::sim {

namespace {

std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::array: return "an array";
    case toml::node_type::table: return "a table";
    case toml::node_type::date:
    case toml::node_type::time:
    case toml::node_type::date_time: return "a date/time";
    default: return "nothing";
  }
}

int line_of(const toml::node* n) {
  return n && n->source().begin.line > 0 ? static_cast<int>(n->source().begin.line) : 0;
}

// Where a node comes from, for messages: "FILE:LINE" (or "FILE" if the line is unknown,
// `fallback` when given), or "--set KEY=VALUE" for a value from the command line.
bool overridden(const Scenario& sc, const toml::node* n) {
  return n && n->source().path && *n->source().path != sc.file;
}
std::string origin(const Scenario& sc, const toml::node* n, int fallback = 0) {
  if (overridden(sc, n) && n->source().path->rfind("--set ", 0) == 0) return *n->source().path;
  if (overridden(sc, n))  // from a base file ([scenario] base)
    return *n->source().path + (line_of(n) ? ":" + std::to_string(line_of(n)) : std::string());
  int line = line_of(n) ? line_of(n) : fallback;
  return line > 0 ? sc.file + ":" + std::to_string(line) : sc.file;
}

class TableReader {
 public:
  TableReader(Scenario& sc, const toml::table* t, std::string section, int line)
      : sc_(sc), t_(t), section_(std::move(section)), line_(line) {}

  bool present() const { return t_ != nullptr; }
  bool has(const std::string& key) const { return t_ && t_->get(key) != nullptr; }

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    std::ostringstream os;
    const toml::node* n = t_ && !key.empty() ? t_->get(key) : nullptr;
    os << (n ? origin(sc_, n, line_) : origin(sc_, t_, line_)) << ": [" << section_ << "]";
    if (!key.empty()) os << " " << key;
    os << ": " << what;
    throw ScenarioError(os.str());
  }

  const toml::node* node(const std::string& key, bool required) {
    used_.insert(key);
    const toml::node* n = t_ ? t_->get(key) : nullptr;
    if (!n && required) fail(key, "missing (required)");
    if (overridden(sc_, n))
      sc_.set_by[section_ + "." + key] = origin(sc_, n);
    else if (n && n->source().begin.line > 0)
      sc_.lines[section_ + "." + key] = static_cast<int>(n->source().begin.line);
    return n;
  }

  std::optional<std::string> str(const std::string& key, bool required) {
    const toml::node* n = node(key, required);
    if (!n) return std::nullopt;
    if (!n->is_string()) fail(key, "expected a string, got " + type_name(*n));
    return std::string(n->as_string()->get());
  }

  double as_number(const std::string& key, const toml::node& n, const std::string& ctx,
                   bool allow_inf = false) const {
    double v;
    if (n.is_integer()) v = static_cast<double>(n.as_integer()->get());
    else if (n.is_floating_point()) v = n.as_floating_point()->get();
    else fail(key, "expected a number" + ctx + ", got " + type_name(n));
    if (std::isnan(v) || (!allow_inf && std::isinf(v)))
      fail(key, "expected a finite number" + ctx);
    return v;
  }

  std::optional<double> num(const std::string& key, bool required) {
    const toml::node* n = node(key, required);
    if (!n) return std::nullopt;
    return as_number(key, *n, "");
  }

  std::optional<std::int64_t> integer(const std::string& key, bool required) {
    const toml::node* n = node(key, required);
    if (!n) return std::nullopt;
    if (!n->is_integer()) fail(key, "expected an integer, got " + type_name(*n));
    return n->as_integer()->get();
  }

  std::optional<bool> boolean(const std::string& key, bool required) {
    const toml::node* n = node(key, required);
    if (!n) return std::nullopt;
    if (!n->is_boolean()) fail(key, "expected true or false, got " + type_name(*n));
    return n->as_boolean()->get();
  }

  std::vector<double> numbers(const std::string& key, bool required, bool allow_inf = false) {
    const toml::node* n = node(key, required);
    if (!n) return {};
    if (!n->is_array()) fail(key, "expected an array of numbers, got " + type_name(*n));
    std::vector<double> out;
    const toml::array& a = *n->as_array();
    for (std::size_t i = 0; i < a.size(); ++i)
      out.push_back(as_number(key, a[i], " at index " + std::to_string(i), allow_inf));
    return out;
  }

  std::vector<std::string> strings(const std::string& key, bool required) {
    const toml::node* n = node(key, required);
    if (!n) return {};
    if (!n->is_array()) fail(key, "expected an array of strings, got " + type_name(*n));
    std::vector<std::string> out;
    const toml::array& a = *n->as_array();
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (!a[i].is_string())
        fail(key, "expected a string at index " + std::to_string(i) + ", got " + type_name(a[i]));
      out.emplace_back(a[i].as_string()->get());
    }
    return out;
  }

  // Every key of the table must have been read.
  void finish() const {
    if (!t_) return;
    for (const auto& [k, v] : *t_) {
      std::string key(k.str());
      if (!used_.count(key)) {
        std::string known;
        for (const std::string& u : used_) known += (known.empty() ? "" : ", ") + u;
        fail(key, "unknown key (known here: " + known + ")");
      }
    }
  }

  // The keys of a free-form table (for [params]).
  std::vector<std::string> keys() const {
    std::vector<std::string> out;
    if (t_)
      for (const auto& [k, v] : *t_) out.emplace_back(k.str());
    return out;
  }

 private:
  Scenario& sc_;
  const toml::table* t_;
  std::string section_;
  int line_;
  std::set<std::string> used_;
};

TableReader table(Scenario& sc, const toml::table& root, const std::string& name, bool required) {
  const toml::node* n = root.get(name);
  if (n && !n->is_table()) {
    std::ostringstream os;
    os << origin(sc, n) << ": [" << name << "]: expected a table, got " << type_name(*n)
       << (n->is_array() ? " (write [" + name + "], not [[" + name + "]])" : std::string());
    throw ScenarioError(os.str());
  }
  TableReader r(sc, n ? n->as_table() : nullptr, name, line_of(n));
  if (!n && required) {
    throw ScenarioError(sc.file + ": [" + name + "]: missing (required table)");
  }
  return r;
}

// [[name]]: an array of tables (absent: empty).
std::vector<const toml::table*> table_array(Scenario& sc, const toml::table& root,
                                            const std::string& name) {
  std::vector<const toml::table*> out;
  const toml::node* n = root.get(name);
  if (!n) return out;
  auto bad = [&](const std::string& what) {
    std::ostringstream os;
    os << origin(sc, n) << ": [[" << name << "]]: " << what;
    throw ScenarioError(os.str());
  };
  if (!n->is_array_of_tables()) bad("expected an array of tables (write [[" + name + "]])");
  for (const toml::node& e : *n->as_array()) out.push_back(e.as_table());
  return out;
}

void read_scenario_table(Scenario& sc, const toml::table& root) {
  TableReader t = table(sc, root, "scenario", true);
  sc.name = *t.str("name", true);
  sc.model = *t.str("model", true);
  sc.controller = *t.str("controller", true);
  sc.estimator = t.str("estimator", false).value_or("");
  sc.sample_time = *t.num("sample_time", true);
  if (!(sc.sample_time > 0)) t.fail("sample_time", "must be > 0");
  sc.duration = *t.num("duration", true);
  if (!(sc.duration > 0)) t.fail("duration", "must be > 0");
  // The ratio first: llround of a ratio beyond long's range (1e300 / 1e-300) is undefined.
  if (!(sc.duration / sc.sample_time <= 1e8)) t.fail("duration", "more than 1e8 samples");
  if (sc.samples() < 1) t.fail("duration", "shorter than one sample_time");
  if (auto n = t.integer("substeps", false)) {
    if (*n < 1 || *n > 100000) t.fail("substeps", "must be in 1..100000");
    sc.substeps = static_cast<int>(*n);
  }
  if (auto n = t.integer("seed", false)) {
    if (*n < 0) t.fail("seed", "must be >= 0");
    sc.seed = static_cast<std::uint64_t>(*n);
  }
  sc.params_from_estimate = t.strings("params_from_estimate", false);
  if (auto n = t.integer("threads", false)) {
    if (*n < 1 || *n > 256) t.fail("threads", "must be in 1..256");
    sc.threads = static_cast<int>(*n);
  }
  if (auto n = t.integer("max_qp_iterations", false)) {
    if (*n < 1 || *n > 1000000000) t.fail("max_qp_iterations", "must be in 1..1000000000");
    sc.max_qp_iterations = static_cast<int>(*n);
  }
  t.finish();
}

void read_profiles(Scenario& sc, const toml::table& root) {
  int k = 0;
  for (const toml::table* pt : table_array(sc, root, "param_profile")) {
    TableReader t(sc, pt, "param_profile " + std::to_string(k++), line_of(pt));
    ParamProfile p;
    p.name = *t.str("name", true);
    p.over = t.str("over", false).value_or("t");
    p.at = t.numbers("at", true);
    p.value = t.numbers("value", true);
    if (p.at.empty()) t.fail("at", "must not be empty");
    if (p.at.size() != p.value.size())
      t.fail("value", "has " + std::to_string(p.value.size()) + " values, `at` has " +
                          std::to_string(p.at.size()));
    for (std::size_t i = 1; i < p.at.size(); ++i)
      if (!(p.at[i] > p.at[i - 1])) t.fail("at", "must be strictly increasing");
    t.finish();
    sc.param_profiles.push_back(std::move(p));
  }
}

// The obstacle's extent ([lo, hi], or center and width) and, from it, the bound the state
// keeps: side "above" (lower = hi + margin) or "below" (upper = lo - margin), where the
// margin is e.g. the car's half width; or explicit lower / upper.
void read_obstacle_extent(TableReader& t, Obstacle& o) {
  o.extent = t.numbers("extent", false);
  if (!o.extent.empty() && (o.extent.size() != 2 || !(o.extent[1] >= o.extent[0])))
    t.fail("extent", "expected [lo, hi] with lo <= hi");
  std::optional<double> center = t.num("center", false), width = t.num("width", false);
  if (center || width) {
    if (!o.extent.empty()) t.fail(width ? "width" : "center", "either `extent` or `center` and `width`, not both");
    if (!center || !width) t.fail(center ? "center" : "width", "`center` and `width` go together");
    if (!(*width >= 0)) t.fail("width", "must be >= 0");
    o.extent = {*center - *width / 2, *center + *width / 2};
  }
  std::optional<std::string> side = t.str("side", false);
  std::optional<double> margin = t.num("margin", false);
  if (side) {
    if (o.lower || o.upper) t.fail("side", "either `side` (and `margin`) or `lower` / `upper`, not both");
    if (o.extent.empty()) t.fail("side", "needs the obstacle's `extent` (or `center` and `width`)");
    if (margin && *margin < 0) t.fail("margin", "must be >= 0");
    if (*side == "above") o.lower = o.extent[1] + margin.value_or(0.0);
    else if (*side == "below") o.upper = o.extent[0] - margin.value_or(0.0);
    else t.fail("side", "expected \"above\" or \"below\", got \"" + *side + "\"");
  } else if (margin) {
    t.fail("margin", "goes with `side`");
  }
  if (!o.lower && !o.upper)
    t.fail("", "needs `lower` or `upper`, or `side` (the side to pass on)");
}

void read_obstacles(Scenario& sc, const toml::table& root) {
  int k = 0;
  for (const toml::table* ot : table_array(sc, root, "obstacle")) {
    TableReader t(sc, ot, "obstacle " + std::to_string(k), line_of(ot));
    Obstacle o;
    o.name = t.str("name", false).value_or("obstacle " + std::to_string(k));
    o.state = *t.str("state", true);
    o.over = t.str("over", false).value_or("t");
    o.from = *t.num("from", true);
    o.to = *t.num("to", true);
    if (!(o.to >= o.from)) t.fail("to", "must be >= from");
    o.lower = t.num("lower", false);
    o.upper = t.num("upper", false);
    if (auto c = t.integer("constraint", false)) {
      if (*c < 0 || *c > 1000000) t.fail("constraint", "must be in 0..1000000");
      o.constraint = static_cast<int>(*c);
    }
    read_obstacle_extent(t, o);
    t.finish();
    sc.obstacles.push_back(std::move(o));
    ++k;
  }
}

// [[fault]] tables: what, where and when (check_scenario resolves `name` and checks
// `index` against the channel's size).
void read_faults(Scenario& sc, const toml::table& root) {
  static const std::set<std::string> kinds = {"zero_frame", "value", "offset", "stale"};
  static const std::set<std::string> channels = {"measurement", "u_applied", "x0"};
  int k = 0;
  for (const toml::table* ft : table_array(sc, root, "fault")) {
    Fault f;
    f.key = "fault " + std::to_string(k++);
    TableReader t(sc, ft, f.key, line_of(ft));
    f.kind = *t.str("kind", true);
    if (!kinds.count(f.kind))
      t.fail("kind", "\"" + f.kind + "\": expected \"zero_frame\", \"value\", \"offset\" or \"stale\"");
    f.channel = t.str("channel", false).value_or("measurement");
    if (!channels.count(f.channel))
      t.fail("channel", "\"" + f.channel + "\": expected \"measurement\", \"u_applied\" or \"x0\"");
    std::optional<std::int64_t> index = t.integer("index", false);
    std::optional<std::string> name = t.str("name", false);
    const bool one_entry = f.kind == "value" || f.kind == "offset";
    if (index && name) t.fail("name", "either `index` or `name`, not both");
    if (one_entry && !index && !name) t.fail("", "kind \"" + f.kind + "\" needs the entry: `index` or `name`");
    if (!one_entry && (index || name))
      t.fail(index ? "index" : "name", "kind \"" + f.kind + "\" corrupts the whole channel: no entry");
    if (index) {
      if (*index < 0 || *index > 1000000) t.fail("index", "must be in 0..1000000");
      f.index = static_cast<int>(*index);
    }
    f.name = name.value_or("");
    if (const toml::node* v = t.node("value", one_entry)) {
      if (!one_entry) t.fail("value", "kind \"" + f.kind + "\" takes no value");
      if (v->is_integer()) f.value = static_cast<double>(v->as_integer()->get());
      else if (v->is_floating_point()) f.value = v->as_floating_point()->get();  // nan, inf too
      else t.fail("value", "expected a number, got " + type_name(*v));
    }
    std::optional<std::int64_t> start = t.integer("start", false);
    std::optional<double> time = t.num("time", false);
    if (start && time) t.fail("time", "either `start` (a sample) or `time` [s], not both");
    if (!start && !time) t.fail("", "needs `start` (the first sample) or `time` [s]");
    if (time && *time < 0) t.fail("time", "must be >= 0");
    if (start && *start < 0) t.fail("start", "must be >= 0");
    f.start = start ? static_cast<long>(std::min<std::int64_t>(*start, 1LL << 40))
                    : static_cast<long>(std::llround(std::min(*time, 1e12) / sc.sample_time));
    if (f.start >= sc.samples())
      t.fail(start ? "start" : "time", "sample " + std::to_string(f.start) + " is beyond the run's " +
                                           std::to_string(sc.samples()) + " samples");
    if (auto n = t.integer("samples", false)) {
      if (*n < 1 || *n > 100000000) t.fail("samples", "must be in 1..100000000");
      f.samples = static_cast<long>(*n);
    }
    if (f.kind == "stale" && f.start < 1) t.fail("start", "a stale channel holds the sample before: start >= 1");
    t.finish();
    sc.faults.push_back(std::move(f));
  }
}

}  // namespace

double ParamProfile::value_at(double where) const {
  std::size_t i = 0;
  while (i + 1 < at.size() && where >= at[i + 1]) ++i;
  return value[i];
}

std::string Scenario::where(const std::string& key) const {
  std::string out = file;
  if (auto it = set_by.find(key); it != set_by.end()) out = it->second;
  else if (auto it = lines.find(key); it != lines.end()) out += ":" + std::to_string(it->second);
  std::size_t dot = key.find('.');
  out += ": [" + key.substr(0, dot) + "]";
  if (dot != std::string::npos) out += " " + key.substr(dot + 1);
  return out + ": ";
}

long Scenario::samples() const {
  return static_cast<long>(std::llround(duration / sample_time));
}

Scenario parse_scenario(const std::string& text, const std::string& file,
                        const std::vector<std::string>& overrides) {
  Scenario sc;
  sc.file = file;
  toml::table root;
  try {
    root = toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << file << ":" << e.source().begin.line << ":" << e.source().begin.column
       << ": TOML syntax error: " << e.description();
    throw ScenarioError(os.str());
  }
  const bool based = apply_base(root, file);
  apply_overrides(root, overrides);
  sc.overrides = overrides;
  if (overrides.empty() && !based) {
    sc.as_run = text;
  } else {
    std::ostringstream os;
    os << "# " << file << " as run" << (based ? ", on its base" : "") << (overrides.empty() ? "" : ", with");
    for (const std::string& o : overrides) os << " " << toml::value<std::string>(override_origin(o));
    os << "\n" << root << "\n";
    sc.as_run = os.str();
  }
  static const std::set<std::string> known = {"scenario", "initial", "reference", "params",
                                              "param_profile", "noise", "measurement",
                                              "limits", "obstacle", "success",
                                              "estimate_group", "fault", "integer"};
  for (const auto& [k, v] : root) {
    if (!known.count(std::string(k.str()))) {
      std::ostringstream os;
      os << origin(sc, &v) << ": [" << k.str() << "]: unknown table (known: scenario, initial, reference, params, "
         << "param_profile, noise, measurement, limits, obstacle, success, estimate_group, fault, integer)";
      throw ScenarioError(os.str());
    }
  }
  read_scenario_table(sc, root);
  {
    TableReader t = table(sc, root, "initial", true);
    sc.x0 = t.numbers("x", true);
    sc.u0 = t.numbers("u", false);
    sc.xhat0 = t.numbers("xhat", false);
    sc.independent0 = t.num("independent", false).value_or(0.0);
    t.finish();
  }
  {
    TableReader t = table(sc, root, "reference", false);
    sc.yref = t.numbers("yref", false);
    sc.yref_terminal = t.numbers("yref_terminal", false);
    t.finish();
  }
  {
    TableReader t = table(sc, root, "params", false);
    for (const std::string& k : t.keys()) sc.params.emplace_back(k, *t.num(k, true));
    t.finish();
  }
  read_profiles(sc, root);
  {
    TableReader t = table(sc, root, "noise", false);
    sc.actuator_sigma = t.numbers("actuator_sigma", false);
    sc.sensor_sigma = t.numbers("sensor_sigma", false);
    for (double s : sc.actuator_sigma)
      if (s < 0) t.fail("actuator_sigma", "standard deviations must be >= 0");
    for (double s : sc.sensor_sigma)
      if (s < 0) t.fail("sensor_sigma", "standard deviations must be >= 0");
    sc.dropout = t.num("dropout", false).value_or(0.0);
    if (!(sc.dropout >= 0 && sc.dropout <= 1)) t.fail("dropout", "a probability: must be in [0, 1]");
    t.finish();
  }
  {
    TableReader t = table(sc, root, "measurement", false);
    sc.measured_states = t.strings("states", false);
    sc.measured_outputs = t.strings("outputs", false);
    sc.measurement_model = t.str("model", false).value_or("");
    if (!sc.measured_states.empty() && !sc.measured_outputs.empty())
      t.fail("outputs", "either `states` or `outputs`, not both");
    t.finish();
  }
  {
    TableReader t = table(sc, root, "limits", false);
    sc.u_lower = t.numbers("u_lower", false, true);  // -inf / inf: no bound
    sc.u_upper = t.numbers("u_upper", false, true);
    sc.x_lower = t.numbers("x_lower", false, true);
    sc.x_upper = t.numbers("x_upper", false, true);
    if (sc.u_lower.size() != sc.u_upper.size())
      t.fail("u_upper", "must have as many values as u_lower");
    sc.constraint_lower = t.numbers("constraint_lower", false, true);
    sc.constraint_upper = t.numbers("constraint_upper", false, true);
    if (sc.constraint_lower.size() != sc.constraint_upper.size())
      t.fail("constraint_upper", "must have as many values as constraint_lower");
    if (sc.x_lower.size() != sc.x_upper.size())
      t.fail("x_upper", "must have as many values as x_lower");
    t.finish();
  }
  read_obstacles(sc, root);
  read_faults(sc, root);
  {
    int k = 0;
    for (const toml::table* gt : table_array(sc, root, "estimate_group")) {
      TableReader t(sc, gt, "estimate_group " + std::to_string(k++), line_of(gt));
      EstimateGroup g;
      g.name = *t.str("name", true);
      g.states = t.strings("states", true);
      t.finish();
      sc.estimate_groups.push_back(std::move(g));
    }
  }
  {
    TableReader t = table(sc, root, "success", false);
    sc.success.target = t.numbers("target", false);
    sc.success.tolerance = t.numbers("tolerance", false);
    if (sc.success.target.size() != sc.success.tolerance.size())
      t.fail(sc.success.target.empty() ? "tolerance" : "target",
             "`target` and `tolerance` go together, with one value per state");
    for (double v : sc.success.tolerance)
      if (v < 0) t.fail("tolerance", "must be >= 0");
    sc.success.after = t.num("after", false);
    sc.success.wrap = t.strings("wrap", false);
    sc.success.max_control_violation = t.num("max_control_violation", false);
    sc.success.max_state_violation = t.num("max_state_violation", false);
    sc.success.obstacles = t.boolean("obstacles", false).value_or(true);
    sc.success.settle_tolerance = t.num("settle_tolerance", false).value_or(0.05);
    sc.success.max_settle_distance = t.num("max_settle_distance", false);
    sc.success.reach_state = t.str("reach_state", false).value_or("");
    sc.success.reach_value = t.num("reach_value", false).value_or(0.0);
    sc.success.reach_tolerance = t.num("reach_tolerance", false).value_or(0.0);
    sc.success.reach_within = t.num("reach_within", false);
    if (sc.success.reach_tolerance < 0) t.fail("reach_tolerance", "must be >= 0");
    if (sc.success.reach_state.empty() && sc.success.reach_within)
      t.fail("reach_within", "needs reach_state (and reach_value, reach_tolerance)");
    t.finish();
  }
  {
    TableReader t = table(sc, root, "integer", false);
    sc.integer.output = t.str("output", false).value_or("");
    sc.integer.lower = t.num("lower", false);
    sc.integer.upper = t.num("upper", false);
    sc.integer.max_violation = t.num("max_violation", false).value_or(0.0);
    if (sc.integer.output.empty() && (sc.integer.lower || sc.integer.upper))
      t.fail(sc.integer.lower ? "lower" : "upper", "bounds the entry of `output`: name it");
    if (!(sc.integer.max_violation >= 0)) t.fail("max_violation", "must be >= 0");
    t.finish();
  }
  return sc;
}

Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw ScenarioError(path + ": no such file");
  if (!std::filesystem::is_regular_file(path, ec))
    throw ScenarioError(path + ": not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(path + ": cannot open the scenario file");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw ScenarioError(path + ": cannot read the scenario file");
  return parse_scenario(ss.str(), path, overrides);
}

}  // namespace rtigen::sim
