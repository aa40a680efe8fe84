// The stylised walk's coefficient table: by joint name and channel, read back exactly, applied to
// another skeleton with the same names, and bad files refused with file:line:column.

#include "toonamp/io/style_table.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "toonamp/io/file.h"

namespace toonamp::io {
namespace {

// Hips (root, 6 channels), Spine (3), an End Site; the given channel order for Spine.
Skeleton three_joints() {
  Skeleton s;
  s.joints.push_back({"Hips", -1, glm::vec3(0.f), glm::quat(1, 0, 0, 0), false});
  s.joints.push_back({"Spine", 0, glm::vec3(0.f, 1.f, 0.f), glm::quat(1, 0, 0, 0), false});
  s.joints.push_back({"Spine_end", 1, glm::vec3(0.f, 1.f, 0.f), glm::quat(1, 0, 0, 0), true});
  return s;
}
std::vector<JointChannels> layout_of(JointChannels spine) { return {root_channels(), spine, JointChannels{}}; }

StyleCoefficients sample_style() {
  StyleCoefficients s;  // root: 3 positions, Z X Y; Spine: Z X Y
  s.maximum_shift = {0, 0, 0, 1.25f, -0.1f, 3.f, 4.5f, 0.f, 1e-7f};
  s.minimum_shift = {0, 0, 0, -2.f, 0.3f, 3.f, -4.5f, 0.f, -1.f / 3.f};
  s.learned = {0, 0, 0, 1, 1, 1, 1, 0, 1};
  return s;
}

TEST(StyleTable, RoundTripsByNameExactly) {
  const Skeleton s = three_joints();
  const std::vector<JointChannels> layout = layout_of(joint_channels());
  NamedStyle named;
  ASSERT_TRUE(name_style(s, layout, sample_style(), named).ok());
  ASSERT_EQ(named.channels.size(), 5u);  // the learned rotation channels only
  const std::string text = format_style_table(named);
  EXPECT_NE(text.find("\"Spine\""), std::string::npos) << text;
  EXPECT_NE(text.find("\"Zrotation\""), std::string::npos) << text;
  NamedStyle back;
  const Status st = parse_style_table(text, "t.json", back);
  ASSERT_TRUE(st.ok()) << st.message();
  StyleCoefficients again;
  ASSERT_TRUE(resolve_style(back, s, layout, again).ok());
  const StyleCoefficients want = sample_style();
  EXPECT_EQ(again.maximum_shift, want.maximum_shift);
  EXPECT_EQ(again.minimum_shift, want.minimum_shift);
  EXPECT_EQ(again.learned, want.learned);
}

// By name and channel: a skeleton that lists Spine's channels in another order (X Y Z) and has
// one more joint gets each shift on the channel of the same name.
TEST(StyleTable, AppliesToAnotherSkeletonWithTheSameNames) {
  const Skeleton s = three_joints();
  NamedStyle named;
  ASSERT_TRUE(name_style(s, layout_of(joint_channels()), sample_style(), named).ok());
  Skeleton other = three_joints();
  other.joints.insert(other.joints.begin() + 1, {"Pelvis", 0, glm::vec3(0.f), glm::quat(1, 0, 0, 0), false});
  other.joints[2].parent = 1;
  other.joints[3].parent = 2;
  JointChannels xyz;
  xyz.count = 3;
  xyz.channels = {Channel::x_rotation, Channel::y_rotation, Channel::z_rotation};
  const std::vector<JointChannels> layout = {root_channels(), joint_channels(), xyz, JointChannels{}};
  StyleCoefficients fitted;
  ASSERT_TRUE(resolve_style(named, other, layout, fitted).ok());
  ASSERT_EQ(fitted.maximum_shift.size(), 12u);  // 6 root, 3 Pelvis, 3 Spine
  EXPECT_EQ(fitted.learned[6] + fitted.learned[7] + fitted.learned[8], 0) << "Pelvis is not in the table";
  EXPECT_EQ(fitted.maximum_shift[9], 0.f);        // Spine X (table: 0, not learned)
  EXPECT_FALSE(fitted.learned[9]);
  EXPECT_EQ(fitted.minimum_shift[10], -1.f / 3.f);  // Spine Y
  EXPECT_EQ(fitted.maximum_shift[11], 4.5f);       // Spine Z
}

struct Bad {
  const char* text;
  const char* message;  // what the error must contain, with its line and column
};

TEST(StyleTable, BadFilesNameLineAndColumn) {
  const Bad bad[] = {
      {"{\"toonamp_style\": 1, \"joints\": {\"Spine\": {\"Xrotation\": {\"maximum\": 1}}}}",
       "t.json:1:56: joint 'Spine' channel Xrotation is missing the field 'minimum'"},
      {"{\"toonamp_style\": 1,\n \"joints\": {\"Spine\": {\"Xposition\": {\"maximum\": 1, \"minimum\": 0}}}}",
       "t.json:2:23: joint 'Spine' lists channel 'Xposition'"},
      {"{\"toonamp_style\": 1, \"joints\": {\"Spine\": {\"Zrotation\": {\"maximum\": 400, \"minimum\": 0}}}}",
       "t.json:1:68: Spine Zrotation maximum is 400 but must be between -360 and 360"},
      {"{\"toonamp_style\": 2, \"joints\": {}}", "t.json:1:19: toonamp_style is 2"},
      {"{\"toonamp_style\": 1, \"joints\": {}, \"gain\": 3}", "t.json:1:36: unknown field 'gain'"},
      {"{\"toonamp_style\": 1, \"joints\": [1]}", "t.json:1:32: joints must be an object"},
      {"{\"toonamp_style\": 1, \"joints\": {\n", "t.json:2:1:"},
  };
  for (const Bad& b : bad) {
    NamedStyle out;
    out.file = "kept";
    const Status st = parse_style_table(b.text, "t.json", out);
    EXPECT_EQ(st.code(), StatusCode::kParse) << b.text;
    EXPECT_NE(st.message().find(b.message), std::string::npos) << st.message() << "\n  wanted: " << b.message;
    EXPECT_EQ(out.file, "kept") << "a refusal writes nothing";
  }
  // A joint the skeleton lacks: named, at its line and column in the file.
  NamedStyle named;
  ASSERT_TRUE(parse_style_table("{\"toonamp_style\": 1,\n  \"joints\": {\"Tail\": {\"Xrotation\": "
                                "{\"maximum\": 1, \"minimum\": 0}}}}",
                                "t.json", named)
                  .ok());
  StyleCoefficients fitted;
  const Status st = resolve_style(named, three_joints(), layout_of(joint_channels()), fitted);
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(st.message().find("t.json:2:23: the style moves joint 'Tail', which this skeleton does not have"),
            std::string::npos)
      << st.message();
}

// Saved atomically: the table is whole on disk, and a save that cannot happen leaves nothing.
TEST(StyleTable, SavesAtomically) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "toonamp_style_table_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  NamedStyle named;
  ASSERT_TRUE(name_style(three_joints(), layout_of(joint_channels()), sample_style(), named).ok());
  const std::string path = (dir / "walk.json").string();
  ASSERT_TRUE(write_style_table(path, named).ok());
  NamedStyle back;
  ASSERT_TRUE(read_style_table(path, back).ok());
  EXPECT_EQ(back.channels.size(), named.channels.size());
  EXPECT_EQ(back.file, path);
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1) << "no temporary left beside the table";
  const Status st = write_style_table((dir / "missing" / "walk.json").string(), named);
  EXPECT_EQ(st.code(), StatusCode::kIo);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace toonamp::io
