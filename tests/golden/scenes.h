#pragma once
// The stroke test scenes of the golden-image and Cairo-coverage tests, built in code.

#include <cmath>
#include <string>
#include <vector>

#include "toonamp/render/stroke_renderer.h"

namespace toonamp::render::golden {

struct Scene {
  std::string name;
  Frame frame;
  std::vector<Stroke> strokes;
};

namespace detail {

inline Stroke polyline(std::vector<glm::vec2> pts, float width, Color color) {
  Stroke s;
  s.color = color;
  for (auto p : pts) s.points.push_back({p, width});
  return s;
}

// n+1 points on a parametric curve, width from w0 to w1 (linearly, or by `width_at`).
template <class F>
Stroke curve(F&& at, int n, float w0, float w1, Color color) {
  Stroke s;
  s.color = color;
  for (int i = 0; i <= n; ++i) {
    const float t = float(i) / float(n);
    s.points.push_back({at(t), w0 + (w1 - w0) * t});
  }
  return s;
}

constexpr float kPi = 3.14159265f;
constexpr Color kBlack{0.f, 0.f, 0.f, 1.f};

}  // namespace detail

inline Scene thin_lines() {
  using namespace detail;
  Scene s{"thin_lines", {}, {}};
  s.frame.width = 256;
  s.frame.height = 160;
  // Ends and edges sit a little off pixel boundaries: a pixel exactly half covered is a tie
  // for the coverage check's alpha >= 0.5 threshold (ours says 0.5, Cairo's 15-row sampling
  // 7/15), not a difference in shape.
  s.strokes.push_back(polyline({{10.2f, 10.5f}, {120.2f, 10.5f}}, 1.f, kBlack));  // on pixel centres
  s.strokes.push_back(polyline({{10.2f, 20.2f}, {120.2f, 20.2f}}, 1.f, kBlack));  // across two rows
  s.strokes.push_back(polyline({{10.5f, 30.f}, {10.5f, 150.f}}, 1.f, kBlack));
  s.strokes.push_back(polyline({{20.f, 30.f}, {120.f, 150.f}}, 1.f, kBlack));    // diagonals
  s.strokes.push_back(polyline({{30.f, 30.f}, {120.f, 60.f}}, 1.f, {0.8f, 0.1f, 0.1f, 1.f}));
  s.strokes.push_back(polyline({{30.f, 40.f}, {50.f, 150.f}}, 1.f, {0.1f, 0.3f, 0.9f, 1.f}));
  s.strokes.push_back(polyline({{130.f, 10.f}, {250.f, 14.f}}, 1.5f, kBlack));
  s.strokes.push_back(polyline({{130.f, 20.f}, {250.f, 26.f}}, 2.f, kBlack));
  // A 1 px spiral and a 1 px zigzag.
  s.strokes.push_back(curve(
      [](float t) {
        const float a = t * 5.f * kPi, r = 4.f + 50.f * t;
        return glm::vec2(190.f + r * std::cos(a), 95.f + r * std::sin(a));
      },
      240, 1.f, 1.f, kBlack));
  Stroke zig;
  zig.color = {0.1f, 0.5f, 0.2f, 1.f};
  for (int i = 0; i < 12; ++i) zig.points.push_back({{60.f + 5.f * float(i), (i % 2) ? 130.f : 145.f}, 1.f});
  s.strokes.push_back(zig);
  return s;
}

inline Scene wide_strokes() {
  using namespace detail;
  Scene s{"wide_strokes", {}, {}};
  s.frame.width = 320;
  s.frame.height = 240;
  s.frame.background = {0.96f, 0.94f, 0.88f, 1.f};
  s.strokes.push_back(polyline({{50.f, 60.f}, {270.f, 70.f}}, 80.f, {0.9f, 0.6f, 0.2f, 1.f}));
  s.strokes.push_back(curve([](float t) { return glm::vec2(40.f + 240.f * t, 200.f - 60.f * std::sin(t * kPi)); },
                            20, 10.f, 90.f, {0.2f, 0.4f, 0.8f, 1.f}));  // a pressure ramp
  s.strokes.push_back(polyline({{160.f, 20.f}, {170.f, 220.f}}, 40.f, {0.1f, 0.1f, 0.1f, 1.f}));
  // Width changing abruptly between points: the hull of two very different discs.
  Stroke bulb;
  bulb.color = {0.7f, 0.1f, 0.3f, 1.f};
  bulb.points = {{{230.f, 150.f}, 6.f}, {{270.f, 140.f}, 70.f}, {{300.f, 200.f}, 4.f}};
  s.strokes.push_back(bulb);
  return s;
}

inline Scene translucent_overlap() {
  using namespace detail;
  Scene s{"translucent_overlap", {}, {}};
  s.frame.width = 320;
  s.frame.height = 240;
  s.strokes.push_back(polyline({{30.f, 60.f}, {290.f, 60.f}}, 50.f, {0.9f, 0.1f, 0.1f, 0.5f}));
  s.strokes.push_back(polyline({{80.f, 20.f}, {120.f, 220.f}}, 40.f, {0.1f, 0.2f, 0.9f, 0.4f}));
  s.strokes.push_back(polyline({{30.f, 200.f}, {290.f, 30.f}}, 30.f, {0.1f, 0.7f, 0.2f, 0.6f}));
  // Many short wide segments (a tight zigzag) in one translucent stroke: blended once.
  Stroke zig;
  zig.color = {0.5f, 0.0f, 0.6f, 0.35f};
  for (int i = 0; i <= 50; ++i) zig.points.push_back({{150.f + 2.5f * float(i), (i % 2) ? 150.f : 162.f}, 28.f});
  s.strokes.push_back(zig);
  // A translucent loop (the stroke crosses itself).
  s.strokes.push_back(curve(
      [](float t) {
        const float a = t * 2.2f * kPi;
        return glm::vec2(70.f + 40.f * std::sin(a) + 60.f * t, 150.f + 35.f * std::cos(a));
      },
      60, 18.f, 18.f, {0.95f, 0.6f, 0.0f, 0.45f}));
  return s;
}

inline Scene sharp_turns() {
  using namespace detail;
  Scene s{"sharp_turns", {}, {}};
  s.frame.width = 320;
  s.frame.height = 200;
  // Acute zigzag (about 11 degrees between legs).
  Stroke zig;
  zig.color = kBlack;
  for (int i = 0; i < 8; ++i) zig.points.push_back({{20.f + 10.f * float(i), (i % 2) ? 20.f : 120.f}, 6.f});
  s.strokes.push_back(zig);
  // Exactly back along itself (180 degrees), opaque and translucent, and with a width change.
  s.strokes.push_back(polyline({{120.f, 30.f}, {220.f, 30.f}, {140.f, 30.f}}, 14.f, {0.2f, 0.3f, 0.8f, 1.f}));
  Stroke back;
  back.color = {0.8f, 0.2f, 0.2f, 0.5f};
  back.points = {{{120.f, 70.f}, 10.f}, {{250.f, 70.f}, 24.f}, {{150.f, 70.f}, 16.f}};
  s.strokes.push_back(back);
  // Hairpins: a tight U made of short segments, and a spike.
  // A hairpin: out, round a 4 px radius turn in short segments, and back, 8 px wide (overlapping).
  Stroke pin;
  pin.color = {0.1f, 0.6f, 0.3f, 0.7f};
  for (int i = 0; i <= 10; ++i) pin.points.push_back({{240.f + 5.f * float(i), 110.f}, 8.f});
  for (int i = 1; i < 12; ++i) {
    const float a = -0.5f * kPi + kPi * float(i) / 12.f;
    pin.points.push_back({{290.f + 4.f * std::cos(a), 114.f + 4.f * std::sin(a)}, 8.f});
  }
  for (int i = 10; i >= 0; --i) pin.points.push_back({{240.f + 5.f * float(i), 118.f}, 8.f});
  s.strokes.push_back(pin);
  s.strokes.push_back(polyline({{30.f, 180.f}, {160.f, 150.f}, {30.f, 165.f}}, 9.f, {0.9f, 0.5f, 0.1f, 1.f}));
  s.strokes.push_back(polyline({{180.f, 190.f}, {230.f, 120.f}, {280.f, 190.f}, {231.f, 121.f}}, 5.f, kBlack));
  return s;
}

inline Scene dots() {
  using namespace detail;
  Scene s{"dots", {}, {}};
  s.frame.width = 256;
  s.frame.height = 160;
  const float widths[] = {1.f, 2.f, 3.f, 5.f, 8.f, 13.f, 21.f, 34.f};
  float x = 12.f;
  for (float w : widths) {
    Stroke d;
    d.color = kBlack;
    d.points = {{{x, 30.f}, w}};
    s.strokes.push_back(d);
    x += w + 12.f;
  }
  // Sub-pixel positions.
  for (int i = 0; i < 8; ++i) {
    Stroke d;
    d.color = {0.8f, 0.1f, 0.2f, 1.f};
    d.points = {{{20.f + 25.f * float(i) + 0.125f * float(i), 80.f + 0.25f * float(i)}, 6.f}};
    s.strokes.push_back(d);
  }
  // A repeated point (all at one place, different widths: the widest wins) and a tiny stroke.
  Stroke rep;
  rep.color = {0.1f, 0.4f, 0.9f, 0.6f};
  rep.points = {{{60.f, 125.f}, 10.f}, {{60.f, 125.f}, 20.f}, {{60.f, 125.f}, 14.f}};
  s.strokes.push_back(rep);
  s.strokes.push_back(polyline({{120.f, 125.f}, {120.4f, 125.2f}}, 16.f, {0.1f, 0.6f, 0.3f, 0.6f}));
  // Overlapping translucent dots of different strokes: these do blend over each other.
  for (int i = 0; i < 3; ++i) {
    Stroke d;
    d.color = {0.9f, 0.5f, 0.f, 0.5f};
    d.points = {{{180.f + 14.f * float(i), 125.f}, 26.f}};
    s.strokes.push_back(d);
  }
  return s;
}

// A small drawing: a cat's head with pressure strokes.
inline Scene drawing() {
  using namespace detail;
  Scene s{"drawing", {}, {}};
  s.frame.width = 256;
  s.frame.height = 256;
  s.frame.background = {1.f, 0.98f, 0.93f, 1.f};
  const Color ink{0.12f, 0.1f, 0.1f, 1.f};
  // Head: a circle with pressure rising and falling.
  Stroke head;
  head.color = ink;
  for (int i = 0; i <= 64; ++i) {
    const float t = float(i) / 64.f, a = t * 2.f * kPi + 0.3f;
    head.points.push_back({{128.f + 80.f * std::cos(a), 140.f + 70.f * std::sin(a)}, 2.f + 5.f * std::sin(t * kPi)});
  }
  s.strokes.push_back(head);
  // Ears.
  s.strokes.push_back(polyline({{62.f, 100.f}, {70.f, 35.f}, {110.f, 75.f}}, 4.f, ink));
  s.strokes.push_back(polyline({{194.f, 100.f}, {186.f, 35.f}, {146.f, 75.f}}, 4.f, ink));
  // Fur of the ears: translucent wide strokes.
  s.strokes.push_back(polyline({{75.f, 75.f}, {74.f, 55.f}, {92.f, 72.f}}, 12.f, {0.95f, 0.6f, 0.6f, 0.5f}));
  s.strokes.push_back(polyline({{181.f, 75.f}, {182.f, 55.f}, {164.f, 72.f}}, 12.f, {0.95f, 0.6f, 0.6f, 0.5f}));
  // Eyes: dots with a highlight.
  for (float ex : {98.f, 158.f}) {
    Stroke eye;
    eye.color = ink;
    eye.points = {{{ex, 128.f}, 18.f}};
    s.strokes.push_back(eye);
    Stroke hl;
    hl.color = {1.f, 1.f, 1.f, 1.f};
    hl.points = {{{ex + 3.f, 124.f}, 5.f}};
    s.strokes.push_back(hl);
  }
  // Nose and mouth: a tapered curve.
  s.strokes.push_back(polyline({{122.f, 150.f}, {134.f, 150.f}, {128.f, 158.f}, {122.f, 150.f}}, 4.f,
                               {0.9f, 0.4f, 0.5f, 1.f}));
  s.strokes.push_back(curve([](float t) { return glm::vec2(104.f + 24.f * t, 166.f + 8.f * std::sin(t * kPi)); }, 12,
                            1.f, 4.f, ink));
  s.strokes.push_back(curve([](float t) { return glm::vec2(128.f + 24.f * t, 166.f + 8.f * std::sin((1.f - t) * kPi) * 1.f); },
                            12, 4.f, 1.f, ink));
  // Whiskers: 1 px.
  for (int side : {-1, 1})
    for (int k = 0; k < 3; ++k) {
      const float y = 150.f + 8.f * float(k);
      s.strokes.push_back(curve(
          [=](float t) {
            return glm::vec2(128.f + float(side) * (30.f + 70.f * t), y + (float(k) - 1.f) * 10.f * t - 6.f * t * (1.f - t));
          },
          10, 1.f, 1.f, ink));
    }
  // A translucent cheek blush that crosses itself.
  s.strokes.push_back(polyline({{80.f, 160.f}, {95.f, 170.f}, {80.f, 172.f}, {94.f, 158.f}}, 10.f,
                               {1.f, 0.4f, 0.4f, 0.35f}));
  return s;
}

// The drawing through a zoomed, shifted view onto a transparent background.
inline Scene drawing_zoomed() {
  Scene s = drawing();
  s.name = "drawing_zoomed";
  s.frame.width = 300;
  s.frame.height = 200;
  s.frame.background = {0.f, 0.f, 0.f, 0.f};
  s.frame.view.origin = {60.f, 70.f};
  s.frame.view.scale = 1.75f;
  return s;
}

inline std::vector<Scene> all_scenes() {
  return {thin_lines(), wide_strokes(), translucent_overlap(), sharp_turns(), dots(), drawing(), drawing_zoomed()};
}

}  // namespace toonamp::render::golden
