// Scene schema validation: defaults, types, ranges, unknown keys with file:line, overrides.
#include <gtest/gtest.h>

#include "fsi/config.hpp"
#include "fsi/error.hpp"

using namespace fsi::config;

namespace {
const Schema& demo_schema() {
  static const Schema s = {
      {"coupling", "doc",
       {{"scheme", Type::String, "\"serial-implicit\"", "", "scheme", {}, {}, {"serial-explicit", "serial-implicit"}},
        {"window", Type::Real, "", "s", "window size", 0.0, {}, {}, true},
        {"max_iterations", Type::Int, "50", "", "max", 1.0, 1000.0}}},
      {"coupling.convergence", "doc", {{"tolerance", Type::Real, "1e-8", "", "tol", 0.0}}},
      {"shape", "doc", {{"kind", Type::String, "", "", "kind"}, {"size", Type::RealList, "[1,1,1]", "m", "s", 0.0}}, true},
  };
  return s;
}

std::string error_of(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    Scene s = Scene::parse(text, "scene.toml", sets);
    s.validate(demo_schema());
  } catch (const fsi::UserError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Config, DefaultsAreFilledAndTypedGettersWork) {
  Scene s = Scene::parse("[coupling]\nwindow = 0.5\n[[shape]]\nkind = 'box'\n", "scene.toml", {});
  s.validate(demo_schema());
  Table c = s.table("coupling");
  EXPECT_EQ(c.string("scheme"), "serial-implicit");
  EXPECT_DOUBLE_EQ(c.real("window"), 0.5);
  EXPECT_EQ(c.integer("max_iterations"), 50);
  EXPECT_DOUBLE_EQ(s.table("coupling.convergence").real("tolerance"), 1e-8);
  auto shapes = s.tables("shape");
  ASSERT_EQ(shapes.size(), 1u);
  EXPECT_EQ(shapes[0].reals("size"), (std::vector<double>{1, 1, 1}));
  EXPECT_NE(s.to_toml().find("max_iterations = 50"), std::string::npos);
}

TEST(Config, UnknownKeyNamesKeyFileLineAndSuggestion) {
  const std::string e = error_of("[coupling]\nwindow = 0.5\nmax_iteratons = 3\n");
  EXPECT_NE(e.find("scene.toml:3"), std::string::npos) << e;
  EXPECT_NE(e.find("coupling.max_iteratons"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'max_iterations'"), std::string::npos) << e;
}

TEST(Config, UnknownTopLevelSection) {
  const std::string e = error_of("[coupling]\nwindow = 1.0\n[couplin]\nx=1\n");
  EXPECT_NE(e.find("scene.toml:3"), std::string::npos) << e;
  EXPECT_NE(e.find("couplin"), std::string::npos) << e;
}

TEST(Config, WrongTypeAndRangeAndChoice) {
  EXPECT_NE(error_of("[coupling]\nwindow = 'big'\n").find("expected a number"), std::string::npos);
  const std::string neg = error_of("[coupling]\nwindow = -0.1\n");
  EXPECT_NE(neg.find("out of range"), std::string::npos) << neg;
  EXPECT_NE(neg.find("scene.toml:2"), std::string::npos) << neg;
  EXPECT_NE(error_of("[coupling]\nwindow = 0\n").find("must be > 0"), std::string::npos);
  EXPECT_NE(error_of("[coupling]\nwindow=1\nscheme='serial-implict'\n").find("did you mean 'serial-implicit'"),
            std::string::npos);
  EXPECT_NE(error_of("[coupling]\nwindow=1\nmax_iterations=2.5\n").find("expected an integer"), std::string::npos);
}

TEST(Config, MissingRequiredKey) {
  const std::string e = error_of("[coupling]\nscheme = 'serial-explicit'\n");
  EXPECT_NE(e.find("missing required key 'coupling.window'"), std::string::npos) << e;
}

TEST(Config, SyntaxErrorHasLine) {
  const std::string e = error_of("[coupling]\nwindow = = 1\n");
  EXPECT_NE(e.find("scene.toml:2"), std::string::npos) << e;
}

TEST(Config, OverridesReplaceAndCreateValues) {
  Scene s = Scene::parse("[coupling]\nwindow = 0.5\n[[shape]]\nkind='box'\n", "scene.toml",
                         {"coupling.window=0.25", "coupling.scheme=serial-explicit", "shape.0.kind=sphere",
                          "coupling.convergence.tolerance=1e-3"});
  s.validate(demo_schema());
  EXPECT_DOUBLE_EQ(s.table("coupling").real("window"), 0.25);
  EXPECT_EQ(s.table("coupling").string("scheme"), "serial-explicit");
  EXPECT_EQ(s.tables("shape")[0].string("kind"), "sphere");
  EXPECT_DOUBLE_EQ(s.table("coupling.convergence").real("tolerance"), 1e-3);
  EXPECT_NE(error_of("[coupling]\nwindow=1\n", {"coupling.windw=2"}).find("did you mean 'window'"), std::string::npos);
  EXPECT_THROW(Scene::parse("", "s", {"novalue"}), fsi::UserError);
}

TEST(Config, OverridesAddressAnElementOfAnArrayOfTablesWithBrackets) {
  const std::string text = "[coupling]\nwindow = 0.5\n[[shape]]\nkind='box'\n[[shape]]\nkind='box'\n";
  Scene s = Scene::parse(text, "scene.toml", {"shape[1].kind=sphere", "shape[0].size=[2.5, 1, 1]"});
  s.validate(demo_schema());
  EXPECT_EQ(s.tables("shape")[0].string("kind"), "box");
  EXPECT_EQ(s.tables("shape")[1].string("kind"), "sphere");
  EXPECT_EQ(s.tables("shape")[0].reals("size"), (std::vector<double>{2.5, 1, 1}));
  for (const char* bad : {"shape[2].kind=sphere", "shape[x].kind=sphere", "shape[].kind=sphere", "shape[0.kind=a",
                          "shape]0[.kind=a", "shape[0]kind=a", "[0].kind=a", "shape[0]=1"})
    EXPECT_THROW(Scene::parse(text, "scene.toml", {bad}), fsi::UserError) << bad;
}

TEST(Config, MarkdownReferenceListsEveryKey) {
  const std::string md = markdown_reference(demo_schema(), "Demo");
  for (const char* k : {"scheme", "window", "max_iterations", "tolerance", "kind", "size"})
    EXPECT_NE(md.find(std::string("`") + k + "`"), std::string::npos) << k;
  EXPECT_NE(md.find("**required**"), std::string::npos);
}
