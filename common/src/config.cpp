// Scene loading, overrides and schema validation (see fsi/config.hpp).
#include "fsi/config.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <sstream>
#include <toml++/toml.h>

#include "fsi/error.hpp"

namespace fsi::config {
namespace {

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string suggestion(const std::string& key, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::max<std::size_t>(3, key.size() / 2) + 1;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(key, c);
    if (d < best_d) best_d = d, best = c;
  }
  return best.empty() ? std::string{} : " (did you mean '" + best + "'?)";
}

std::string where(const std::string& file, const toml::source_region& src) {
  std::string s = file;
  if (src.begin.line > 0) s += ":" + std::to_string(src.begin.line);
  return s;
}

const char* type_name(Type t) {
  switch (t) {
    case Type::Bool: return "boolean";
    case Type::Int: return "integer";
    case Type::Real: return "number";
    case Type::String: return "string";
    case Type::RealList: return "array of numbers";
    case Type::IntList: return "array of integers";
    case Type::StringList: return "array of strings";
  }
  return "?";
}

std::string join_path(const std::string& a, const std::string& b) { return a.empty() ? b : a + "." + b; }

// Checks one value against its parameter row; returns an error text or "".
std::string check_scalar(const Param& p, const toml::node& v, Type t) {
  double x = 0.0;
  switch (t) {
    case Type::Bool: return v.is_boolean() ? "" : "expected a boolean";
    case Type::String: {
      if (!v.is_string()) return "expected a string";
      const std::string s = *v.value<std::string>();
      if (!p.choices.empty() && std::find(p.choices.begin(), p.choices.end(), s) == p.choices.end()) {
        std::string all;
        for (const auto& c : p.choices) all += (all.empty() ? "" : ", ") + c;
        return "'" + s + "' is not one of: " + all + suggestion(s, p.choices);
      }
      return "";
    }
    case Type::Int:
      if (!v.is_integer()) return "expected an integer";
      x = double(*v.value<std::int64_t>());
      // Callers narrow integers to int: a key without its own bound is limited to 32 bits so a
      // larger value is refused here instead of wrapping silently.
      if (!p.max && x > double(std::numeric_limits<std::int32_t>::max()))
        return "value " + std::to_string(*v.value<std::int64_t>()) + " is out of range: must be <= " +
               std::to_string(std::numeric_limits<std::int32_t>::max());
      if (!p.min && x < double(std::numeric_limits<std::int32_t>::min()))
        return "value " + std::to_string(*v.value<std::int64_t>()) + " is out of range: must be >= " +
               std::to_string(std::numeric_limits<std::int32_t>::min());
      break;
    case Type::Real:
      if (!v.is_number()) return "expected a number";
      x = *v.value<double>();
      if (!std::isfinite(x)) return "must be finite";
      break;
    default: return "internal: not a scalar type";
  }
  std::ostringstream msg;
  if (p.min && (p.min_exclusive ? !(x > *p.min) : !(x >= *p.min)))
    msg << "value " << x << " is out of range: must be " << (p.min_exclusive ? "> " : ">= ") << *p.min;
  else if (p.max && !(x <= *p.max))
    msg << "value " << x << " is out of range: must be <= " << *p.max;
  return msg.str();
}

std::string check_value(const Param& p, const toml::node& v) {
  Type elem;
  switch (p.type) {
    case Type::RealList: elem = Type::Real; break;
    case Type::IntList: elem = Type::Int; break;
    case Type::StringList: elem = Type::String; break;
    default: return check_scalar(p, v, p.type);
  }
  const toml::array* arr = v.as_array();
  if (!arr) return std::string("expected an ") + type_name(p.type);
  for (const auto& e : *arr) {
    std::string err = check_scalar(p, e, elem);
    if (!err.empty()) return "element: " + err;
  }
  return "";
}

toml::table parse_default(const Param& p) {
  try {
    return toml::parse("v = " + p.default_toml);
  } catch (const toml::parse_error& e) {
    throw std::logic_error("schema default of '" + p.key + "' is not TOML: " + p.default_toml);
  }
}

// Sets root[path] = value, creating tables on the way. Path elements that are integers index
// into arrays of tables (schedule.phase.1.scheme).
// An element of an array of tables is addressed as `a.b[0].c` (toml++'s path syntax) or `a.b.0.c`.
std::string dotted_indices(const std::string& path, const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (path[i] == ']') throw UserError("--set " + text + ": ']' without '[' in '" + path + "'");
    if (path[i] != '[') {
      out += path[i];
      continue;
    }
    const std::size_t close = path.find(']', i);
    const std::string idx = close == std::string::npos ? "" : path.substr(i + 1, close - i - 1);
    if (idx.empty() || idx.find_first_not_of("0123456789") != std::string::npos || i == 0 ||
        (close + 1 < path.size() && path[close + 1] != '.' && path[close + 1] != '['))
      throw UserError("--set " + text + ": malformed index in '" + path + "' (write a.b[0].c)");
    out += "." + idx;
    i = close;
  }
  return out;
}

void set_path(toml::table& root, const std::string& bracketed, toml::node&& value, const std::string& text) {
  const std::string path = dotted_indices(bracketed, text);
  std::vector<std::string> parts;
  std::stringstream ss(path);
  for (std::string part; std::getline(ss, part, '.');) parts.push_back(part);
  if (parts.empty() || std::any_of(parts.begin(), parts.end(), [](auto& s) { return s.empty(); }))
    throw UserError("--set " + text + ": malformed key path '" + path + "'");
  toml::table* t = &root;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    toml::node* next = t->get(parts[i]);
    if (!next) next = &t->insert_or_assign(parts[i], toml::table{}).first->second;
    if (toml::array* arr = next->as_array()) {
      std::size_t idx = 0;
      try { idx = std::stoul(parts[i + 1]); } catch (...) {
        throw UserError("--set " + text + ": '" + parts[i] + "' is an array; give an index");
      }
      if (idx >= arr->size() || !(*arr)[idx].is_table())
        throw UserError("--set " + text + ": index " + parts[i + 1] + " out of range for '" + parts[i] + "'");
      t = (*arr)[idx].as_table();
      ++i;
      if (i + 1 >= parts.size()) throw UserError("--set " + text + ": cannot replace a whole table");
      continue;
    }
    t = next->as_table();
    if (!t) throw UserError("--set " + text + ": '" + parts[i] + "' is not a table");
  }
  t->insert_or_assign(parts.back(), std::move(value));
}

}  // namespace

// ---------------------------------------------------------------- Table

Table::Table(std::string path, const toml::table* node, const Section* section, std::string file)
    : path_(std::move(path)), node_(node), section_(section), file_(std::move(file)) {}

namespace {
const toml::node& need(const toml::table* t, const std::string& path, const std::string& key) {
  const toml::node* n = t->get(key);
  if (!n) throw std::logic_error("config: '" + join_path(path, key) + "' read before validation or not in schema");
  return *n;
}
}  // namespace

bool Table::has(const std::string& key) const { return node_->get(key) != nullptr; }
bool Table::boolean(const std::string& key) const { return *need(node_, path_, key).value<bool>(); }
std::int64_t Table::integer(const std::string& key) const { return *need(node_, path_, key).value<std::int64_t>(); }
double Table::real(const std::string& key) const { return *need(node_, path_, key).value<double>(); }
std::string Table::string(const std::string& key) const { return *need(node_, path_, key).value<std::string>(); }

std::vector<double> Table::reals(const std::string& key) const {
  std::vector<double> out;
  for (const auto& e : *need(node_, path_, key).as_array()) out.push_back(*e.value<double>());
  return out;
}
std::vector<std::int64_t> Table::integers(const std::string& key) const {
  std::vector<std::int64_t> out;
  for (const auto& e : *need(node_, path_, key).as_array()) out.push_back(*e.value<std::int64_t>());
  return out;
}
std::vector<std::string> Table::strings(const std::string& key) const {
  std::vector<std::string> out;
  for (const auto& e : *need(node_, path_, key).as_array()) out.push_back(*e.value<std::string>());
  return out;
}

std::vector<Table> Table::tables(const std::string& key) const {
  std::vector<Table> out;
  const toml::node* n = node_->get(key);
  if (!n) return out;
  for (const auto& e : *n->as_array()) out.emplace_back(join_path(path_, key), e.as_table(), nullptr, file_);
  return out;
}

Table Table::sub(const std::string& key) const {
  const toml::node& n = need(node_, path_, key);
  return Table(join_path(path_, key), n.as_table(), nullptr, file_);
}

void Table::fail(const std::string& key, const std::string& message) const {
  const toml::node* n = node_->get(key);
  const auto& src = n ? n->source() : node_->source();
  throw UserError(where(file_, src) + ": " + join_path(path_, key) + ": " + message);
}

// ---------------------------------------------------------------- Scene

Scene::Scene() : root_(std::make_unique<toml::table>()) {}
Scene::Scene(Scene&&) noexcept = default;
Scene& Scene::operator=(Scene&&) noexcept = default;
Scene::~Scene() = default;

Scene Scene::load(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  std::ifstream in(file);
  if (!in) throw UserError("cannot read scene file '" + file.string() + "'");
  std::stringstream text;
  text << in.rdbuf();
  return parse(text.str(), file.string(), overrides);
}

Scene Scene::parse(const std::string& text, const std::string& name, const std::vector<std::string>& overrides) {
  Scene s;
  s.file_ = name;
  try {
    *s.root_ = toml::parse(std::string_view(text), std::string_view(name));
  } catch (const toml::parse_error& e) {
    throw UserError(where(name, e.source()) + ": TOML syntax error: " + std::string(e.description()));
  }
  for (const auto& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0) throw UserError("--set " + o + ": expected key=value");
    const std::string key = o.substr(0, eq), value = o.substr(eq + 1);
    toml::table parsed;
    try {
      parsed = toml::parse(std::string_view("v = " + value), std::string_view("--set"));
    } catch (const toml::parse_error&) {
      parsed = toml::table{{"v", value}};  // a bare word is a string
    }
    set_path(*s.root_, key, std::move(*parsed.get("v")), o);
  }
  return s;
}

namespace {
const toml::node* find_path(const toml::table& root, const std::string& path) {
  return root.at_path(path).node();
}

toml::table& ensure_table(toml::table& root, const std::string& path, const std::string& file) {
  toml::table* t = &root;
  std::stringstream ss(path);
  std::string walked;
  for (std::string part; std::getline(ss, part, '.');) {
    walked = join_path(walked, part);
    toml::node* n = t->get(part);
    if (!n) n = &t->insert_or_assign(part, toml::table{}).first->second;
    t = n->as_table();
    if (!t) throw UserError(where(file, n->source()) + ": '" + walked + "' must be a table");
  }
  return *t;
}
}  // namespace

void Scene::validate(const Schema& schema, const std::vector<std::string>& other_top_level) {
  for (const auto& s : schema) schema_.push_back(s);
  std::vector<std::string> known;  // every section path validated so far
  for (const auto& s : schema_) known.push_back(s.path);

  auto check_table = [&](toml::table& t, const Section& sec) {
    std::vector<std::string> keys;
    for (const auto& p : sec.params) keys.push_back(p.key);
    for (const auto& k : known)
      if (k.rfind(sec.path + ".", 0) == 0 && k.find('.', sec.path.size() + 1) == std::string::npos)
        keys.push_back(k.substr(sec.path.size() + 1));
    for (auto&& [k, v] : t) {
      const std::string key(k.str());
      auto p = std::find_if(sec.params.begin(), sec.params.end(), [&](auto& q) { return q.key == key; });
      if (p == sec.params.end()) {
        if (std::find(known.begin(), known.end(), join_path(sec.path, key)) != known.end()) continue;
        throw UserError(where(file_, k.source()) + ": unknown key '" + join_path(sec.path, key) + "'" +
                        suggestion(key, keys));
      }
      std::string err = check_value(*p, v);
      if (!err.empty())
        throw UserError(where(file_, v.source()) + ": " + join_path(sec.path, key) + ": " + err +
                        (p->unit.empty() ? "" : " [" + p->unit + "]"));
    }
    for (const auto& p : sec.params) {
      if (t.get(p.key)) continue;
      if (p.default_toml.empty())
        throw UserError(where(file_, t.source()) + ": missing required key '" + join_path(sec.path, p.key) +
                        "' (" + p.doc + ")");
      toml::table d = parse_default(p);
      t.insert_or_assign(p.key, std::move(*d.get("v")));
    }
  };

  for (const auto& sec : schema) {
    if (sec.repeated) {
      toml::node* n = const_cast<toml::node*>(find_path(*root_, sec.path));
      if (!n) continue;
      toml::array* arr = n->as_array();
      if (!arr || !arr->is_array_of_tables())
        throw UserError(where(file_, n->source()) + ": '" + sec.path + "' must be an array of tables ([[" +
                        sec.path + "]])");
      for (auto& e : *arr) check_table(*e.as_table(), sec);
    } else {
      check_table(ensure_table(*root_, sec.path, file_), sec);
    }
  }
  const bool any = std::find(other_top_level.begin(), other_top_level.end(), "*") != other_top_level.end();
  if (any) return;
  std::vector<std::string> top = other_top_level;
  for (const auto& k : known) top.push_back(k.substr(0, k.find('.')));
  for (auto&& [k, v] : *root_) {
    const std::string key(k.str());
    if (std::find(top.begin(), top.end(), key) == top.end())
      throw UserError(where(file_, k.source()) + ": unknown section or key '" + key + "'" + suggestion(key, top));
  }
}

bool Scene::has(const std::string& path) const { return find_path(*root_, path) != nullptr; }

Table Scene::table(const std::string& path) const {
  const toml::node* n = find_path(*root_, path);
  if (!n || !n->is_table()) throw std::logic_error("config: section '" + path + "' not validated");
  auto sec = std::find_if(schema_.begin(), schema_.end(), [&](auto& s) { return s.path == path; });
  return Table(path, n->as_table(), sec == schema_.end() ? nullptr : &*sec, file_);
}

std::vector<Table> Scene::tables(const std::string& path) const {
  std::vector<Table> out;
  const toml::node* n = find_path(*root_, path);
  if (!n) return out;
  for (const auto& e : *n->as_array()) out.emplace_back(path, e.as_table(), nullptr, file_);
  return out;
}

std::string Scene::to_toml() const {
  std::ostringstream out;
  out << "# resolved scene (all defaults filled in) from " << file_ << "\n" << *root_ << "\n";
  return out.str();
}

std::string markdown_reference(const Schema& schema, const std::string& title) {
  std::ostringstream md;
  md << "## " << title << "\n\n";
  for (const auto& s : schema) {
    md << "### `" << (s.repeated ? "[[" + s.path + "]]" : "[" + s.path + "]") << "`\n\n" << s.doc << "\n\n";
    md << "| key | type | default | unit | range / choices | description |\n|---|---|---|---|---|---|\n";
    for (const auto& p : s.params) {
      std::string range;
      if (!p.choices.empty())
        for (const auto& c : p.choices) range += (range.empty() ? "" : ", ") + c;
      else if (p.min || p.max) {
        std::ostringstream r;
        if (p.min) r << (p.min_exclusive ? "> " : "≥ ") << *p.min;
        if (p.min && p.max) r << ", ";
        if (p.max) r << "≤ " << *p.max;
        range = r.str();
      }
      md << "| `" << p.key << "` | " << type_name(p.type) << " | "
         << (p.default_toml.empty() ? "**required**" : "`" + p.default_toml + "`") << " | " << p.unit << " | "
         << range << " | " << p.doc << " |\n";
    }
    md << "\n";
  }
  return md.str();
}

}  // namespace fsi::config
