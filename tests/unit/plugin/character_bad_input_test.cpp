// Character and bad input: a clip that does not fit the skeleton, or settings it cannot take, get
// a clear error and leave the Character exactly as it was (every output compared bit for bit);
// and set_clip, the call that takes another clip, plays it from its start.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "character_fixtures.h"
#include "toonamp/character.h"

namespace toonamp {
namespace {

using namespace test_character;

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

// Everything a Character shows: its outputs, its settings as read back, its prepared clip (posed at
// a few times) and its legs.
struct Snapshot {
  double time = 0.0, duration = 0.0;
  std::vector<glm::quat> rotations;
  std::vector<glm::vec3> translations, scales;
  std::vector<glm::mat4> model, palette;
  std::vector<glm::quat> prepared;  // amplified_pose_at at four times
  std::vector<int> legs, extremes;
  float exaggerate = 0.f, frequency = 0.f;
  size_t springs = 0;
  glm::vec3 position{0.f};
  int clip_frames = 0;

  explicit Snapshot(Character& ch) {
    time = ch.time();
    duration = ch.duration();
    rotations = ch.local_pose().rotations;
    translations = ch.local_pose().translations;
    scales = ch.local_pose().scales;
    model.assign(ch.model_matrices().begin(), ch.model_matrices().end());
    palette.resize(model.size());
    EXPECT_TRUE(ch.skinning_palette(palette).ok());
    Pose at = rest_pose(ch.skeleton());
    for (const double t : {0.0, 0.37, 1.1, 1.9}) {
      ch.amplified_pose_at(t, at);
      prepared.insert(prepared.end(), at.rotations.begin(), at.rotations.end());
    }
    for (const Limb& l : ch.legs()) legs.insert(legs.end(), {l.upper, l.middle, l.end});
    extremes = ch.time_shift_extremes();
    exaggerate = ch.settings().exaggerate;
    springs = ch.settings().springs.size();
    frequency = springs ? ch.settings().springs[0].spring.frequency : 0.f;
    position = ch.placement().position;
    clip_frames = ch.clip().frame_count;
  }
  friend bool operator==(const Snapshot& a, const Snapshot& b) {
    return a.time == b.time && a.duration == b.duration && same_bits(a.rotations, b.rotations) &&
           same_bits(a.translations, b.translations) && same_bits(a.scales, b.scales) && same_bits(a.model, b.model) &&
           same_bits(a.palette, b.palette) && same_bits(a.prepared, b.prepared) && a.legs == b.legs &&
           a.extremes == b.extremes && a.exaggerate == b.exaggerate && a.springs == b.springs &&
           a.frequency == b.frequency && a.position == b.position && a.clip_frames == b.clip_frames;
  }
};

// A live character with everything on, stepped a little, and its twin fed the same calls.
CharacterSettings everything_on() {
  CharacterSettings settings = plain(20.f);
  settings.springs = {tail_chain()};
  settings.bone_squash = {"Spine"};
  settings.foot_lock = true;
  settings.jump = true;
  settings.cartoon_filter = 1.f;
  settings.time_shift = 0.3f;
  return settings;
}

// A clip that does not fit the walker, and the words its refusal must have.
struct BadClip {
  const char* what;
  Clip clip;
  std::string words;
};

std::vector<BadClip> bad_clips(const Skeleton& s) {
  const Clip good = swinging(s);
  std::vector<BadClip> bad;
  Clip c = good;
  c.joint_count = s.size() - 1;
  bad.push_back({"a joint short", c, "clip has " + std::to_string(s.size() - 1) + " joints, skeleton has " + std::to_string(s.size())});
  c = good;
  c.rotations.pop_back();
  bad.push_back({"a rotation short", c, "key arrays do not match"});
  c = good;
  c.rotations[static_cast<size_t>(5 * s.size() + s.find("Spine"))].x = std::nanf("");
  bad.push_back({"a NaN rotation", c, "frame 5, joint 'Spine' is not finite"});
  c = good;
  c.translations[static_cast<size_t>(7 * s.size())].y = INFINITY;
  bad.push_back({"an infinite translation", c, "frame 7, joint 'Hips' is not finite"});
  c = good;
  c.rotations[static_cast<size_t>(3 * s.size() + s.find("Head"))] = glm::quat(0.f, 0.f, 0.f, 0.f);
  bad.push_back({"a zero rotation", c, "frame 3, joint 'Head' has a zero rotation"});
  c = good;
  c.scales.assign(static_cast<size_t>(s.size()), glm::vec3(1.f));
  bad.push_back({"scales for one frame", c, "scales do not match"});
  c = good;
  c.weight_count = 2;
  bad.push_back({"morph weights missing", c, "morph weights do not match"});
  c = make_clip(s, 1, 30.0, [](double, Pose&) {});
  bad.push_back({"one key", c, "has 1 keys; it needs at least 2"});
  c = good;
  c.frame_time = 0.0;
  bad.push_back({"no frame time", c, "frame_time"});
  c = good;
  c.frame_time = std::nan("");
  bad.push_back({"a NaN frame time", c, "frame_time"});
  return bad;
}

TEST(CharacterBadInput, CreateRefusesAClipThatDoesNotFitAndChangesNothing) {
  const Skeleton s = tailed_walker();
  Character ch = make(s, swinging(s), everything_on());
  ch.step(0.4f);
  const Snapshot before(ch);
  for (const BadClip& b : bad_clips(s)) {
    const Status st = Character::create(s, b.clip, everything_on(), ch);
    EXPECT_EQ(st.code(), StatusCode::kInvalidArgument) << b.what;
    EXPECT_NE(st.message().find("Character::create"), std::string::npos) << b.what << ": " << st.message();
    EXPECT_NE(st.message().find(b.words), std::string::npos) << b.what << ": " << st.message();
    EXPECT_TRUE(Snapshot(ch) == before) << b.what << " changed the character";
    Character empty;
    EXPECT_FALSE(Character::create(std::make_shared<const Skeleton>(s), std::make_shared<const Clip>(b.clip), everything_on(), empty).ok())
        << b.what;
    EXPECT_FALSE(empty.valid()) << b.what;
  }
}

TEST(CharacterBadInput, SetClipRefusesAClipThatDoesNotFitAndChangesNothing) {
  const Skeleton s = tailed_walker();
  Character ch = make(s, swinging(s), everything_on()), twin = make(s, swinging(s), everything_on());
  for (Character* c : {&ch, &twin}) {
    ASSERT_TRUE(c->set_placement({{0.3f, 0.f, 0.f}}).ok());
    c->step(0.55f);
  }
  const Snapshot before(ch);
  for (const BadClip& b : bad_clips(s)) {
    const Status st = ch.set_clip(b.clip);
    EXPECT_EQ(st.code(), StatusCode::kInvalidArgument) << b.what;
    EXPECT_NE(st.message().find("Character::set_clip"), std::string::npos) << b.what << ": " << st.message();
    EXPECT_NE(st.message().find(b.words), std::string::npos) << b.what << ": " << st.message();
    EXPECT_TRUE(Snapshot(ch) == before) << b.what << " changed the character";
    EXPECT_FALSE(ch.set_clip(std::make_shared<const Clip>(b.clip)).ok()) << b.what;
  }
  EXPECT_NE(ch.set_clip(std::shared_ptr<const Clip>()).message().find("null"), std::string::npos);
  Character empty;
  EXPECT_NE(empty.set_clip(swinging(s)).message().find("empty"), std::string::npos);
  // Played on, the refused calls left no trace: the same bits as the twin that never had them.
  for (int f = 0; f < 90; ++f) {
    for (Character* c : {&ch, &twin}) {
      ASSERT_TRUE(c->set_placement({{0.3f + 0.01f * static_cast<float>(f), 0.f, 0.f}}).ok());
      c->step(1.f / 60.f);
    }
    ASSERT_TRUE(Snapshot(ch) == Snapshot(twin)) << "frame " << f;
  }
}

TEST(CharacterBadInput, SetSettingsRefusesAndChangesNothing) {
  const Skeleton s = tailed_walker();
  Character ch = make(s, swinging(s), everything_on()), twin = make(s, swinging(s), everything_on());
  for (Character* c : {&ch, &twin}) c->step(0.7f);
  const Snapshot before(ch);
  struct Bad {
    const char* words;
    CharacterSettings settings;
  };
  std::vector<Bad> bad;
  CharacterSettings b = everything_on();
  b.exaggerate = INFINITY;
  b.time_shift = 0.6f;  // with a new table that would be built if the rest were good
  bad.push_back({"exaggerate", b});
  b = everything_on();
  b.springs[0].spring.frequency = 40.f;
  b.time_shift = -0.2f;
  bad.push_back({"the largest stable frequency", b});
  b = everything_on();
  b.springs.push_back(tail_chain());  // the same chain twice
  bad.push_back({"which an earlier chain turns too", b});
  b = everything_on();
  b.legs = {{"LeftUpLeg", "LeftLeg", "Tail3"}};
  bad.push_back({"legs[0].ankle", b});
  b = everything_on();
  b.bone_squash = {"Spine", "Nose"};
  bad.push_back({"bone_squash[1]", b});
  b = everything_on();
  b.style.coefficients.maximum_shift = {1.f};
  b.style.coefficients.minimum_shift = {0.f};
  b.style.coefficients.learned = {1};
  bad.push_back({"style.layout", b});
  b = everything_on();
  b.max_substeps = 0;
  bad.push_back({"max_substeps", b});
  for (const Bad& x : bad) {
    const Status st = ch.set_settings(x.settings);
    EXPECT_EQ(st.code(), StatusCode::kInvalidArgument) << x.words;
    EXPECT_NE(st.message().find(x.words), std::string::npos) << st.message();
    EXPECT_TRUE(Snapshot(ch) == before) << x.words << " changed the character";
  }
  for (int f = 0; f < 60; ++f) {
    for (Character* c : {&ch, &twin}) c->step(1.f / 45.f);
    ASSERT_TRUE(Snapshot(ch) == Snapshot(twin)) << "frame " << f;
  }
}

// A new clip plays from its start with the same settings: without springs, exactly the pose a
// fresh Character of that clip has; with them, the springs swing on instead of restarting.
TEST(CharacterBadInput, SetClipPlaysTheNewClipFromItsStart) {
  const Skeleton s = tailed_walker();
  const Clip walk = swinging(s), slide = slide_and_stop(s);
  CharacterSettings settings = everything_on();
  settings.springs.clear();
  settings.bone_squash.clear();
  Character ch = make(s, walk, settings);
  ch.step(0.8f);
  ASSERT_TRUE(ch.set_clip(slide).ok());
  EXPECT_EQ(ch.time(), 0.0);
  EXPECT_EQ(ch.clip().frame_count, slide.frame_count);
  Character fresh = make(s, slide, settings);
  EXPECT_NEAR(ch.duration(), fresh.duration(), 1e-12);
  for (int f = 0; f < 100; ++f) {
    ASSERT_TRUE(same_bits(Snapshot(ch).model, Snapshot(fresh).model)) << "frame " << f;
    ASSERT_EQ(ch.legs().size(), fresh.legs().size());
    ch.step(1.f / 50.f);
    fresh.step(1.f / 50.f);
  }

  // With the tail: it keeps its swing across the switch, so it differs from a fresh tail at rest
  // on the new clip, then settles onto the same motion.
  CharacterSettings tail = plain(0.f);
  tail.springs = {tail_chain()};
  Character swinging_tail = make(s, walk, tail), fresh_tail = make(s, slide, tail);
  for (int f = 0; f < 48; ++f) swinging_tail.step(1.f / 60.f);
  ASSERT_TRUE(swinging_tail.set_clip(slide).ok());
  const int tip = s.find("Tail_End");
  float first = 0.f, last = 0.f;
  for (int f = 0; f < 600; ++f) {
    swinging_tail.step(1.f / 60.f);
    fresh_tail.step(1.f / 60.f);
    const float apart = glm::length(position_of(swinging_tail.model_matrices()[tip]) - position_of(fresh_tail.model_matrices()[tip]));
    if (f < 10) first = std::max(first, apart);
    if (f >= 590) last = std::max(last, apart);
  }
  EXPECT_GT(first, 1e-3f) << "the swing must go on across the switch";
  EXPECT_LT(last, 1e-3f * first) << "and die down onto the new clip's";
}

}  // namespace
}  // namespace toonamp
