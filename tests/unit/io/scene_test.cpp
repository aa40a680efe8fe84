#include "toonamp/io/scene.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "io_status.h"
#include "toonamp/io/json.h"

namespace toonamp::io {
namespace {

// Parses text expecting a kParse Status; returns it so tests can check the position and message.
test::Failed expect_error(const std::string& text) {
  Scene s;
  Status st = parse_scene(text, "scene.json", s);
  if (st.ok()) ADD_FAILURE() << "no error for:\n" << text;
  EXPECT_TRUE(st.ok() || st.code() == StatusCode::kParse) << st.message();
  return test::Failed(std::move(st));
}

TEST(SceneFile, ReadsStrokesCanvasAndColours) {
  const Scene s = test::scene_of(R"({
    "toonamp": 1,
    "canvas": {"width": 320, "height": 200, "background": "#102030"},
    "strokes": [
      {"color": "#ff000080", "width": 3, "points": [[1, 2], [3.5, 4, 7]]},
      {"color": [0, 0.5, 1], "points": [[0, 0]]}
    ]
  })", "a.json");
  EXPECT_EQ(s.canvas.width, 320u);
  EXPECT_EQ(s.canvas.height, 200u);
  EXPECT_FLOAT_EQ(s.canvas.background.g, 32.f / 255.f);
  ASSERT_EQ(s.strokes.size(), 2u);
  EXPECT_FLOAT_EQ(s.strokes[0].color.a, 128.f / 255.f);
  EXPECT_FLOAT_EQ(s.strokes[0].points[0].width, 3.f);
  EXPECT_FLOAT_EQ(s.strokes[0].points[1].width, 7.f);
  EXPECT_FLOAT_EQ(s.strokes[0].points[1].position.x, 3.5f);
  EXPECT_FLOAT_EQ(s.strokes[1].color.b, 1.f);
  EXPECT_FLOAT_EQ(s.strokes[1].color.a, 1.f);
}

TEST(SceneFile, RoundTripIsExact) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> coord(-5000.f, 5000.f), unit(0.f, 1.f);
  Scene s;
  s.canvas = {1280, 720, {0.25f, 0.5f, 1.f, 1.f}};
  for (int i = 0; i < 50; ++i) {
    Stroke st;
    // Colours that are not 8-bit values must survive too.
    st.color = i % 2 ? Color{unit(rng), unit(rng), unit(rng), unit(rng)} : Color{1.f, 0.f, 0.f, 1.f};
    for (int k = 0; k < 1 + i; ++k) st.points.push_back({{coord(rng), coord(rng)}, unit(rng) * 40.f});
    s.strokes.push_back(st);
  }
  const std::string text = to_scene_json(s);
  const Scene back = test::scene_of(text, "rt.json");
  EXPECT_EQ(back, s);
  EXPECT_EQ(to_scene_json(back), text);
}

TEST(SceneFile, SyntaxErrorsNameLineAndColumn) {
  test::Failed e = expect_error("{\n  \"toonamp\": 1,\n  \"strokes\": [\n    {\"points\": [[1, 2],]}\n  ]\n}");
  EXPECT_EQ(e.line(), 4u);
  EXPECT_EQ(e.column(), 24u);
  EXPECT_NE(std::string(e.what()).find("scene.json:4:24: trailing comma"), std::string::npos) << e.what();

  e = expect_error("{\"toonamp\": 1, \"strokes\": [");
  EXPECT_EQ(e.line(), 1u);
  EXPECT_NE(e.message().find("end of the file"), std::string::npos) << e.what();

  e = expect_error("");
  EXPECT_NE(e.message().find("empty"), std::string::npos) << e.what();

  e = expect_error("{\"toonamp\": 1, \"toonamp\": 1}");
  EXPECT_NE(e.message().find("duplicate field"), std::string::npos);
  EXPECT_EQ(e.column(), 16u);

  e = expect_error("{\"toonamp\": 1}\n{}");
  EXPECT_EQ(e.line(), 2u);
  e = expect_error("{\"toonamp\": 01}");
  EXPECT_NE(e.message().find("leading zeros"), std::string::npos);
  e = expect_error("{\"toonamp\": 1e999}");
  EXPECT_NE(e.message().find("out of range"), std::string::npos);
  e = expect_error("{\"toonamp\": 1, \"x\": \"abc\ndef\"}");
  EXPECT_NE(e.message().find("control character"), std::string::npos);
}

TEST(SceneFile, VersionIsRequiredAndChecked) {
  test::Failed e = expect_error("{\"strokes\": []}");
  EXPECT_NE(e.message().find("missing the field 'toonamp'"), std::string::npos) << e.what();
  e = expect_error("{\n\"toonamp\": 2}");
  EXPECT_EQ(e.line(), 2u);
  EXPECT_NE(e.message().find("unknown scene version 2"), std::string::npos) << e.what();
  e = expect_error("{\"toonamp\": \"1\"}");
  EXPECT_NE(e.message().find("version"), std::string::npos);
  e = expect_error("[1, 2]");
  EXPECT_NE(e.message().find("must be an object"), std::string::npos);
}

TEST(SceneFile, SemanticErrorsPointAtTheValue) {
  test::Failed e = expect_error("{\"toonamp\": 1,\n \"strokes\": [{\"points\": [[1, 2]], \"colour\": \"#fff\"}]}");
  EXPECT_EQ(e.line(), 2u);
  EXPECT_EQ(e.column(), 35u);
  EXPECT_NE(e.message().find("unknown field 'colour' in a stroke"), std::string::npos) << e.what();

  e = expect_error("{\"toonamp\": 1, \"strokes\": [{\"points\": [[1, \"a\"]]}]}");
  EXPECT_NE(e.message().find("y must be a number"), std::string::npos) << e.what();
  EXPECT_EQ(e.column(), 44u);
  e = expect_error("{\"toonamp\": 1, \"strokes\": [{\"points\": []}]}");
  EXPECT_NE(e.message().find("has 0 items"), std::string::npos) << e.what();
  e = expect_error("{\"toonamp\": 1, \"strokes\": [{\"points\": [[1, 2, -3]]}]}");
  EXPECT_NE(e.message().find("point width is -3"), std::string::npos) << e.what();
  e = expect_error("{\"toonamp\": 1, \"strokes\": [{\"color\": \"#12345g\", \"points\": [[1, 2]]}]}");
  EXPECT_NE(e.message().find("hex digit"), std::string::npos) << e.what();
  e = expect_error("{\"toonamp\": 1, \"canvas\": {\"width\": 0}}");
  EXPECT_NE(e.message().find("canvas width is 0"), std::string::npos) << e.what();
  e = expect_error("{\"toonamp\": 1, \"canvas\": {\"width\": 100.5}}");
  EXPECT_NE(e.message().find("whole number"), std::string::npos) << e.what();
}

TEST(SceneFile, SizesAreBounded) {
  SceneLimits limits;
  limits.max_points_total = 10;
  std::string text = "{\"toonamp\": 1, \"strokes\": [";
  for (int i = 0; i < 6; ++i) text += std::string(i ? "," : "") + "{\"points\": [[0,0],[1,1]]}";
  text += "]}";
  Scene big;
  const Status st = parse_scene(text, "big.json", big, limits);
  EXPECT_EQ(st.code(), StatusCode::kParse);
  EXPECT_NE(st.message().find("more than 10 stroke points"), std::string::npos) << st.message();
  // Deep nesting is refused rather than overflowing the stack.
  const std::string deep = "{\"toonamp\": 1, \"x\": " + std::string(100000, '[') + "}";
  test::Failed e = expect_error(deep);
  EXPECT_NE(e.message().find("nesting is deeper"), std::string::npos) << e.what();
}

TEST(SceneFile, MissingFileIsAClearError) {
  Scene s;
  s.canvas.width = 7;
  const Status st = load_scene("/nonexistent/dir/scene.json", s);
  EXPECT_EQ(st.code(), StatusCode::kIo);
  EXPECT_EQ(st.message().rfind("/nonexistent/dir/scene.json: cannot open file", 0), 0u) << st.message();
  EXPECT_EQ(s.canvas.width, 7u) << "a failed read leaves the output alone";
}

TEST(SceneFile, SaveIsAtomicAndLeavesNoTemporaries) {
  const auto dir = std::filesystem::temp_directory_path() / "toonamp_scene_save_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto path = (dir / "s.json").string();
  Scene s;
  s.strokes.push_back({{{{1.f, 2.f}, 3.f}}, {}});
  ASSERT_TRUE(save_scene(path, s).ok());
  EXPECT_EQ(test::load_scene_file(path), s);
  // A save into a missing folder fails, naming it, and touches nothing.
  const Status st = save_scene((dir / "missing" / "s.json").string(), s);
  EXPECT_EQ(st.code(), StatusCode::kIo);
  EXPECT_NE(st.message().find("missing/s.json: cannot create a file there"), std::string::npos) << st.message();
  std::size_t files = 0;
  for (const auto& f : std::filesystem::directory_iterator(dir)) files += f.is_regular_file();
  EXPECT_EQ(files, 1u);
  std::filesystem::remove_all(dir);
}

TEST(SceneFile, RandomMutationsNeverCrash) {
  // Every mutation of a valid file either parses or fails with a located kParse Status.
  const std::string base = R"({"toonamp": 1, "canvas": {"width": 64, "height": 64},
    "strokes": [{"color": "#ff0000", "width": 2, "points": [[1, 2], [3, 4, 5], [6e1, -7.5]]}]})";
  std::mt19937 rng(42);
  const std::string alphabet = "{}[],:\"0123456789.-eE#tfnul \\\n";
  for (int i = 0; i < 20000; ++i) {
    std::string t = base;
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int k = 0; k < edits; ++k) {
      const std::size_t at = rng() % t.size();
      switch (rng() % 3) {
        case 0: t[at] = alphabet[rng() % alphabet.size()]; break;
        case 1: t.erase(at, 1 + rng() % 3); break;
        default: t.insert(at, 1, alphabet[rng() % alphabet.size()]);
      }
    }
    Scene s;
    if (const Status st = parse_scene(t, "m.json", s); !st) {
      ASSERT_EQ(st.code(), StatusCode::kParse) << t;
      ASSERT_GT(test::error_parts(st).line, 0u) << t;
    }
  }
}

}  // namespace
}  // namespace toonamp::io
