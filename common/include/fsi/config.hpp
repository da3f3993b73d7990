#pragma once
// Scene files: TOML, validated against one schema table per section (shared/STYLE.md).
// Each parameter's name, type, default, unit, range and doc live in one Param row; validation,
// error messages, the resolved scene and docs/config-reference.md are all made from it.
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace toml {
inline namespace v3 {
class table;
}
}  // namespace toml

namespace fsi::config {

enum class Type { Bool, Int, Real, String, RealList, IntList, StringList };

struct Param {
  std::string key;
  Type type;
  std::string default_toml;  // default as a TOML literal ("0.01", "\"serial-implicit\"", "[1,2]");
                             // empty = required
  std::string unit;          // "" for dimensionless / not a quantity
  std::string doc;
  std::optional<double> min{};  // inclusive range for Int/Real (each element for lists)
  std::optional<double> max{};
  std::vector<std::string> choices{};  // allowed values for String
  bool min_exclusive = false;          // range lower bound is exclusive (e.g. dt > 0)
};

// A section is a TOML table at a dotted path ("coupling", "fluid.bc"). repeated = an array of
// tables ([[schedule.phase]]). A program validates the sections it owns.
struct Section {
  std::string path;
  std::string doc;
  std::vector<Param> params;
  bool repeated = false;
};

using Schema = std::vector<Section>;

// A validated table: every parameter of its schema present (defaults filled in).
class Table {
 public:
  Table(std::string path, const toml::table* node, const Section* section, std::string file);
  bool boolean(const std::string& key) const;
  std::int64_t integer(const std::string& key) const;
  double real(const std::string& key) const;  // Int values are accepted as Real
  std::string string(const std::string& key) const;
  std::vector<double> reals(const std::string& key) const;
  std::vector<std::int64_t> integers(const std::string& key) const;
  std::vector<std::string> strings(const std::string& key) const;
  bool has(const std::string& key) const;
  // Sub-tables of a repeated section ([[path.key]]), each validated with its own schema.
  std::vector<Table> tables(const std::string& key) const;
  Table sub(const std::string& key) const;  // nested non-repeated section
  const std::string& path() const { return path_; }
  // Throws UserError naming key, file and line (for checks across keys, e.g. ranges that depend
  // on other values).
  [[noreturn]] void fail(const std::string& key, const std::string& message) const;

 private:
  std::string path_;
  const toml::table* node_;
  const Section* section_;
  std::string file_;
};

class Scene {
 public:
  // Parses the file and applies "a.b.c=value" overrides (value parsed as TOML, else as a bare
  // string). Throws UserError on syntax errors (file:line) or malformed overrides.
  static Scene load(const std::filesystem::path& file, const std::vector<std::string>& overrides);
  static Scene parse(const std::string& text, const std::string& name,
                     const std::vector<std::string>& overrides);
  Scene(Scene&&) noexcept;
  Scene& operator=(Scene&&) noexcept;
  ~Scene();

  // Validates the given sections (fills defaults), checking every key and sub-table against
  // the schema. Top-level keys that are neither in `schema` nor in `other_top_level` are errors.
  // Sections of `schema` that are absent from the file are created with their defaults.
  // other_top_level = {"*"} skips the top-level check (a participant checks only its sections).
  void validate(const Schema& schema, const std::vector<std::string>& other_top_level = {});
  Table table(const std::string& path) const;
  std::vector<Table> tables(const std::string& path) const;  // a repeated top-level section
  bool has(const std::string& path) const;
  // The resolved scene as TOML text (after validate: all defaults filled in).
  std::string to_toml() const;
  const std::string& file() const { return file_; }

 private:
  Scene();
  std::unique_ptr<toml::table> root_;
  std::string file_;
  std::vector<Section> schema_;  // the sections validated so far
};

// Schema of the sections every program shares: [run], [[participant]], [output], [checkpoint].
const Schema& common_schema();

// Markdown reference of a schema (docs/config-reference.md is generated from all schemas).
std::string markdown_reference(const Schema& schema, const std::string& title);

}  // namespace fsi::config
