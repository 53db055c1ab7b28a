#include "vectors.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <set>
#include <stdexcept>
#include <utility>

namespace gftest {
namespace {

using nlohmann::json;

[[noreturn]] void fail(const std::string& where, const std::string& what) {
  throw std::runtime_error(where + ": " + what);
}

/** An object holding only the given keys (docs/grasp-format.md: unknown keys are errors). */
const json& object(const json& j, std::initializer_list<const char*> allowed, const std::string& where) {
  if (!j.is_object()) {
    fail(where, "expected an object");
  }
  for (const auto& item : j.items()) {
    if (std::none_of(allowed.begin(), allowed.end(), [&](const char* k) { return item.key() == k; })) {
      fail(where, "unknown key '" + item.key() + "'");
    }
  }
  return j;
}

double number(const json& j, const std::string& where) {
  if (!j.is_number()) {
    fail(where, "expected a number, found " + j.dump());
  }
  return j.get<double>();
}

std::vector<double> numbers(const json& j, std::size_t count, const std::string& where) {
  if (!j.is_array() || j.size() != count) {
    fail(where, "expected " + std::to_string(count) + " numbers");
  }
  std::vector<double> out;
  for (const json& x : j) {
    out.push_back(number(x, where));
  }
  return out;
}

void copy3(const json& j, double out[3], const std::string& where) {
  const std::vector<double> x = numbers(j, 3, where);
  std::copy(x.begin(), x.end(), out);
}

/** A MODEL object: hard and frictionless take no other key, soft its torsion. */
GfContactModel read_model(const json& model, const std::string& where) {
  const std::string kind = object(model, {"kind", "torsion"}, where).at("kind").get<std::string>();
  if (kind == "soft") {
    return GfContactModel{GF_CONTACT_SOFT, number(model.at("torsion"), where + " torsion")};
  }
  object(model, {"kind"}, where);
  if (kind == "hard") {
    return GfContactModel{GF_CONTACT_HARD, 0.0};
  }
  if (kind == "frictionless") {
    return GfContactModel{GF_CONTACT_FRICTIONLESS, 0.0};
  }
  fail(where, "unknown contact model '" + kind + "'");
}

void read_contacts(const json& contacts, Vector& v) {
  for (const json& c : contacts) {
    const std::string where = v.grasp + " contact " + std::to_string(v.contacts.size());
    object(c, {"position", "normal", "tangent", "friction", "model"}, where);
    const GfContactModel model = c.contains("model") ? read_model(c["model"], where) : GfContactModel{GF_CONTACT_HARD, 0.0};
    v.models.push_back(model);
    GfContact out{};
    copy3(c.at("position"), out.position, where);
    copy3(c.at("normal"), out.normal, where);
    if (c.contains("tangent")) {
      copy3(c["tangent"], out.tangent, where);
    }
    // A frictionless contact's friction may be omitted (it is not read): 0 here.
    out.friction = model.kind == GF_CONTACT_FRICTIONLESS && !c.contains("friction") ? 0.0 : number(c.at("friction"), where);
    v.contacts.push_back(out);
    v.friction.push_back(out.friction);
  }
  v.num_contacts = v.contacts.size();
}

void read_grasp_matrix(const json& g, Vector& v) {
  v.friction = g.at("friction").get<std::vector<double>>();
  v.num_contacts = v.friction.size();
  if (g.contains("models")) {
    for (const json& m : g["models"]) {
      v.models.push_back(read_model(m, v.grasp + " models"));
    }
    if (v.models.size() != v.num_contacts) {
      fail(v.grasp, "one model per contact");
    }
  }
  const json& columns = g.at("grasp_matrix");
  if (!columns.is_array() || columns.size() != num_forces(v)) {
    fail(v.grasp, "grasp_matrix needs one column per force component");
  }
  for (const json& column : columns) {
    const std::vector<double> x = numbers(column, 6, v.grasp + " grasp_matrix");
    v.grasp_matrix.insert(v.grasp_matrix.end(), x.begin(), x.end());
  }
}

/** One value or one per contact; `null` (unbounded, docs/grasp-format.md) reads as `unbounded`. */
std::vector<double> limit_values(const json& j, std::size_t n, double unbounded, const std::string& where) {
  const auto value = [&](const json& x) { return x.is_null() ? unbounded : number(x, where); };
  if (!j.is_array()) {
    return std::vector<double>(n, value(j));
  }
  if (j.size() != n) {
    fail(where, "one limit per contact");
  }
  std::vector<double> out;
  for (const json& x : j) {
    out.push_back(value(x));
  }
  return out;
}

void read_limits(const json& l, Vector& v) {
  const std::string where = v.grasp + " normal_force_limits";
  object(l, {"min", "max"}, where);
  const std::size_t n = v.num_contacts;
  // A null minimum is not defined: only a maximum can be unbounded.
  const std::vector<double> lo = l.contains("min") ? limit_values(l["min"], n, NAN, where) : std::vector<double>(n, 0.0);
  const std::vector<double> hi =
      l.contains("max") ? limit_values(l["max"], n, INFINITY, where) : std::vector<double>(n, INFINITY);
  if (std::any_of(lo.begin(), lo.end(), [](double x) { return std::isnan(x); })) {
    fail(where, "min cannot be null");
  }
  if (l.value("min", json()).is_array() || l.value("max", json()).is_array()) {
    v.min_normal_force = lo;
    v.max_normal_force = hi;
  } else {
    v.options.min_normal_force = lo.at(0);
    v.options.max_normal_force = hi.at(0);
  }
}

uint32_t named(const json& j, std::initializer_list<std::pair<const char*, uint32_t>> names, const std::string& where) {
  const std::string name = j.get<std::string>();
  for (const auto& [key, value] : names) {
    if (name == key) {
      return value;
    }
  }
  fail(where, "unknown value '" + name + "'");
}

void read_options(const json& o, GfOptions& options, const std::string& grasp) {
  const std::string where = grasp + " options";
  object(o, {"friction_model", "pyramid_faces", "method", "step_size", "tolerance", "max_iterations"}, where);
  if (o.contains("friction_model")) {
    options.friction_model = named(o["friction_model"],
                                   {{"outer_pyramid", GF_FRICTION_MODEL_OUTER_PYRAMID},
                                    {"inner_pyramid", GF_FRICTION_MODEL_INNER_PYRAMID},
                                    {"exact_cone", GF_FRICTION_MODEL_EXACT_CONE}},
                                   where);
  }
  if (o.contains("method")) {
    options.method = named(o["method"], {{"exact", GF_METHOD_EXACT}, {"dual_gradient", GF_METHOD_DUAL_GRADIENT}}, where);
  }
  if (o.contains("pyramid_faces")) {
    options.pyramid_faces = o["pyramid_faces"].get<uint32_t>();
  }
  if (o.contains("step_size")) {
    options.step_size = number(o["step_size"], where);
  }
  if (o.contains("tolerance")) {
    options.tolerance = number(o["tolerance"], where);
  }
  if (o.contains("max_iterations")) {
    options.max_iterations = o["max_iterations"].get<uint32_t>();
  }
}

void read_case(const json& c, Vector& v) {
  const std::string case_name = c.at("name").get<std::string>();
  v.name = v.grasp + "_" + case_name;
  object(c, {"name", "wrench", "expect"}, v.name);
  const std::vector<double> w = numbers(c.at("wrench"), 6, v.name + " wrench");
  std::copy(w.begin(), w.end(), v.wrench.begin());
  const json& e = object(c.at("expect"), {"status", "force_norm", "forces", "tolerance"}, v.name + " expect");
  const std::string status = e.at("status").get<std::string>();
  if (status != "optimal" && status != "infeasible") {
    fail(v.name, "unknown status '" + status + "'");
  }
  v.feasible = status == "optimal";
  if (e.contains("force_norm") || e.contains("forces")) {
    if (!v.feasible) {
      fail(v.name, "an infeasible case has no expected figures");
    }
    v.tolerance = number(e.at("tolerance"), v.name + " tolerance");
  }
  if (e.contains("force_norm")) {
    v.norm = std::make_pair(number(e["force_norm"], v.name), v.tolerance);
  }
  if (e.contains("forces")) {
    v.forces = numbers(e["forces"], num_forces(v), v.name + " forces");
  }
}

void read_grasp(const json& g, std::vector<Vector>& out) {
  Vector base;
  base.grasp = g.at("name").get<std::string>();
  object(g, {"name", "contacts", "grasp_matrix", "friction", "models", "normal_force_limits", "options", "cases"},
         base.grasp);
  if (g.contains("contacts") == g.contains("grasp_matrix")) {
    fail(base.grasp, "either contacts or grasp_matrix");
  }
  if (g.contains("contacts")) {
    if (g.contains("friction") || g.contains("models")) {
      fail(base.grasp, "friction and models belong to the contacts");
    }
    read_contacts(g["contacts"], base);
  } else {
    read_grasp_matrix(g, base);
  }
  if (g.contains("options")) {
    read_options(g["options"], base.options, base.grasp);
  }
  if (g.contains("normal_force_limits")) {
    read_limits(g["normal_force_limits"], base);
  }
  const json& cases = g.at("cases");
  if (!cases.is_array() || cases.empty()) {
    fail(base.grasp, "a grasp needs cases");
  }
  for (const json& c : cases) {
    Vector v = base;
    read_case(c, v);
    out.push_back(std::move(v));
  }
}

}  // namespace

std::vector<GfContactModel> contact_models(const Vector& v) {
  return v.models.empty() ? std::vector<GfContactModel>(v.num_contacts, GfContactModel{GF_CONTACT_HARD, 0.0})
                          : v.models;
}

std::size_t components(const GfContactModel& model) {
  return model.kind == GF_CONTACT_SOFT ? 4 : model.kind == GF_CONTACT_FRICTIONLESS ? 1 : 3;
}

std::size_t num_forces(const Vector& v) {
  std::size_t n = 0;
  for (const GfContactModel& m : contact_models(v)) {
    n += components(m);
  }
  return n;
}

std::pair<std::vector<double>, std::vector<double>> normal_force_limits(const Vector& v) {
  if (!v.min_normal_force.empty()) {
    return {v.min_normal_force, v.max_normal_force};
  }
  return {std::vector<double>(v.num_contacts, v.options.min_normal_force),
          std::vector<double>(v.num_contacts, v.options.max_normal_force)};
}

std::vector<Vector> load_vectors(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw std::runtime_error("cannot open " + path);
  }
  const json file = json::parse(in);
  object(file, {"format", "version", "description", "grasps"}, path);
  if (file.at("format") != "graspforce-grasps" || file.at("version") != 1) {
    fail(path, "not a graspforce-grasps file of version 1");
  }
  std::vector<Vector> out;
  for (const json& g : file.at("grasps")) {
    read_grasp(g, out);
  }
  return out;
}

const std::vector<Vector>& shared_vectors() {
  static const std::vector<Vector> vectors = load_vectors(GRASPFORCE_VECTORS);
  return vectors;
}

VectorCounts count_vectors(const std::vector<Vector>& vectors) {
  std::set<std::string> grasps, matrix, limited, per_contact, soft, frictionless;
  VectorCounts n;
  for (const Vector& v : vectors) {
    grasps.insert(v.grasp);
    ++n.cases;
    n.infeasible += v.feasible ? 0 : 1;
    n.with_norm += v.norm ? 1 : 0;
    n.with_forces += v.forces ? 1 : 0;
    if (v.contacts.empty()) {
      matrix.insert(v.grasp);
      ++n.matrix_cases;
    }
    if (!v.min_normal_force.empty()) {
      per_contact.insert(v.grasp);
    }
    if (!v.min_normal_force.empty() || v.options.min_normal_force > 0.0 || std::isfinite(v.options.max_normal_force)) {
      limited.insert(v.grasp);
    }
    n.cone_cases += v.options.friction_model == GF_FRICTION_MODEL_EXACT_CONE ? 1 : 0;
    for (const GfContactModel& m : v.models) {
      if (m.kind == GF_CONTACT_SOFT) {
        soft.insert(v.grasp);
      } else if (m.kind == GF_CONTACT_FRICTIONLESS) {
        frictionless.insert(v.grasp);
      }
    }
  }
  n.grasps = grasps.size();
  n.matrix_grasps = matrix.size();
  n.limited_grasps = limited.size();
  n.per_contact_limited_grasps = per_contact.size();
  n.soft_grasps = soft.size();
  n.frictionless_grasps = frictionless.size();
  return n;
}

}  // namespace gftest
