// The JSON reader on its own: the line it names for a key path is the line where that key or
// element is in the text (found here by searching the text), repeated keys are caught within an
// object but not across objects, and the typed accessors accept and refuse what they say.
#include <string>

#include <gtest/gtest.h>

#include "scene/error.hpp"
#include "scene/json_reader.hpp"

namespace valo::scene {
namespace {

// The 1-based line of the first occurrence of `needle` in `text`.
int lineOf(const std::string& text, const std::string& needle) {
  const auto at = text.find(needle);
  EXPECT_NE(at, std::string::npos) << needle;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
}

std::string failure(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

const std::string kText = R"({
  "name": "x",
  "objects": [
    {"a": 1},
    {
      "b": [10,
            20,
            [30, 31]],
      "c": {"deep": {"er": true}}
    }
  ],
  "last": 64.0
})";

TEST(JsonReader, TheLineOfAKeyPathIsWhereItIsInTheText) {
  const auto doc = JsonDocument::parse(kText, "t.json");
  const JsonNode root = doc->root();
  EXPECT_EQ(doc->lineOf({}), 1);
  EXPECT_EQ(doc->lineOf({{"name"}}), lineOf(kText, "\"name\""));
  EXPECT_EQ(doc->lineOf({{"objects"}, {"", 0}, {"a"}}), lineOf(kText, "\"a\""));
  EXPECT_EQ(doc->lineOf({{"objects"}, {"", 1}, {"b"}, {"", 1}}), lineOf(kText, "20,"));
  EXPECT_EQ(doc->lineOf({{"objects"}, {"", 1}, {"b"}, {"", 2}, {"", 1}}), lineOf(kText, "31"));
  EXPECT_EQ(doc->lineOf({{"objects"}, {"", 1}, {"c"}, {"deep"}, {"er"}}), lineOf(kText, "\"er\""));
  EXPECT_EQ(doc->lineOf({{"last"}}), lineOf(kText, "\"last\""));
  EXPECT_EQ(doc->lineOf({{"missing"}}), 0);
  // And the error a node raises names that line and its path.
  const JsonNode er = root.at("objects")[1].at("c").at("deep").at("er");
  EXPECT_EQ(failure([&] { er.number(); }), "t.json:" + std::to_string(lineOf(kText, "\"er\"")) +
                                               ": objects[1].c.deep.er: must be a number (got boolean)");
}

TEST(JsonReader, ARepeatedKeyIsAnErrorWithinOneObjectOnly) {
  EXPECT_EQ(failure([] { JsonDocument::parse("{\"a\": 1,\n\"b\": {\"a\": 2, \"c\": 3},\n\"a\": 4}", "d.json"); }),
            "d.json:3: duplicate key \"a\" (also on line 1; JSON keeps only one of them)");
  EXPECT_EQ(
      failure([] { JsonDocument::parse("{\"l\": [{\"k\": 1}, {\"k\": 2}], \"m\": {\"k\": {\"k\": 3}}}", "ok.json"); }),
      "no error");
  EXPECT_NE(failure([] {
              JsonDocument::parse("[{\"x\": 1, \"y\": 2,\n \"x\": 3}]", "e.json");
            }).find("e.json:2: duplicate key \"x\""),
            std::string::npos);
}

TEST(JsonReader, TypedAccessorsAcceptAndRefuseWhatTheySay) {
  const auto doc = JsonDocument::parse(
      R"({"i": 64.0, "f": 64.5, "big": 1e300, "neg": -3, "v": [1, 2, 3], "v2": [1, 2], "z": [0, 0, 0], "tiny": [1e-320, 0, 0], "s": "phong"})",
      "a.json");
  const JsonNode r = doc->root();
  EXPECT_EQ(r.at("i").integer(1, 100), 64);
  EXPECT_NE(failure([&] { r.at("f").integer(1, 100); }).find("must be an integer (got 64.5)"), std::string::npos);
  EXPECT_NE(failure([&] { r.at("big").integer(1, 100); }).find("must be in 1..100 (got 1e+300)"), std::string::npos);
  EXPECT_NE(failure([&] { r.at("neg").integer(1, 100); }).find("must be in 1..100 (got -3)"), std::string::npos);
  EXPECT_NE(failure([&] { r.at("neg").numberAbove(0); }).find("must be > 0 (got -3)"), std::string::npos);
  EXPECT_EQ(r.at("v").vec3(), glm::dvec3(1, 2, 3));
  EXPECT_NE(failure([&] { r.at("v2").vec3(); }).find("must be an array of 3 numbers (got 2 elements)"),
            std::string::npos);
  EXPECT_NE(failure([&] { r.at("z").direction(); }).find("must not be [0, 0, 0]"), std::string::npos);
  EXPECT_EQ(r.at("tiny").direction(), glm::dvec3(1, 0, 0));
  EXPECT_EQ(r.at("s").choice({"phong", "blinn-phong"}), "phong");
  EXPECT_NE(failure([&] { r.at("s").choice({"flat"}); }).find("must be one of flat (got \"phong\")"),
            std::string::npos);
  EXPECT_NE(failure([&] { r.expectObject({"i"}); }).find("unknown key (expected one of: i)"), std::string::npos);
  EXPECT_NE(failure([&] { r.at("nothere"); }).find("missing required key \"nothere\""), std::string::npos);
}

}  // namespace
}  // namespace valo::scene
