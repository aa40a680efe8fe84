#include "toonamp/skeleton/clip.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "toonamp/skeleton/rotation.h"

namespace toonamp {

KeyPosition key_position(double frame_time, int frame_count, double time, Wrap wrap) {
  KeyPosition k;
  if (frame_count <= 1 || !(frame_time > 0.0) || !std::isfinite(time)) return k;
  const double last = static_cast<double>(frame_count - 1);
  double f = time / frame_time;
  // A time computed as frame * frame_time lands on that key, not a hair before it.
  if (const double r = std::round(f); std::fabs(f - r) < 1e-6) f = r;
  if (wrap == Wrap::loop) {
    // The loop's period covers the last key back to the first: the last key is reached at
    // `duration` and the clip wraps there.
    f = std::fmod(f, last);
    if (f < 0.0) f += last;
  } else {
    f = f < 0.0 ? 0.0 : (f > last ? last : f);
  }
  int key = static_cast<int>(f);
  if (key >= frame_count - 1) key = frame_count - 1;
  k.key = key;
  k.next = key + 1 < frame_count ? key + 1 : key;
  k.alpha = static_cast<float>(f - key);
  return k;
}

void sample(const Clip& clip, double time, Pose& out, Wrap wrap) {
  const KeyPosition k = key_position(clip.frame_time, clip.frame_count, time, wrap);
  const int n = clip.joint_count;
  if (clip.frame_count == 0) return;
  const glm::quat* ra = &clip.rotations[static_cast<size_t>(k.key) * n];
  const glm::quat* rb = &clip.rotations[static_cast<size_t>(k.next) * n];
  const glm::vec3* ta = &clip.translations[static_cast<size_t>(k.key) * n];
  const glm::vec3* tb = &clip.translations[static_cast<size_t>(k.next) * n];
  const float a = k.alpha;
  for (int j = 0; j < n; ++j) {
    out.rotations[j] = nlerp(ra[j], rb[j], a);
    out.translations[j] = ta[j] + (tb[j] - ta[j]) * a;
  }
  sample_scales_and_weights(clip.scales, n, clip.weights, clip.weight_count, k, out);
}

void sample_scales_and_weights(std::span<const glm::vec3> scales, int n, std::span<const float> weights,
                               int weight_count, const KeyPosition& k, Pose& out) {
  const float a = k.alpha;
  const size_t first = static_cast<size_t>(k.key), second = static_cast<size_t>(k.next);
  if (!scales.empty() && out.scales.size() >= static_cast<size_t>(n) && scales.size() >= (second + 1) * n) {
    const glm::vec3* sa = &scales[first * n];
    const glm::vec3* sb = &scales[second * n];
    for (int j = 0; j < n; ++j) out.scales[j] = sa[j] + (sb[j] - sa[j]) * a;
  }
  if (weight_count > 0 && out.weights.size() == static_cast<size_t>(weight_count) &&
      weights.size() >= (second + 1) * weight_count) {
    const float* wa = &weights[first * weight_count];
    const float* wb = &weights[second * weight_count];
    for (int i = 0; i < weight_count; ++i) out.weights[i] = wa[i] + (wb[i] - wa[i]) * a;
  }
}

std::span<const float> weights_for(const Clip& clip, const Pose& pose, int joint) {
  return weights_for(clip.morph_tracks, pose, joint);
}

std::span<const float> weights_for(std::span<const MorphTrack> tracks, const Pose& pose, int joint) {
  for (const MorphTrack& t : tracks)
    if (t.joint == joint && t.first >= 0 && t.count >= 0 &&
        pose.weights.size() >= static_cast<size_t>(t.first) + static_cast<size_t>(t.count))
      return std::span<const float>(pose.weights).subspan(static_cast<size_t>(t.first), static_cast<size_t>(t.count));
  return {};
}

void size_weights(const Clip& clip, Pose& pose) { pose.weights.assign(static_cast<size_t>(clip.weight_count), 0.f); }

int moving_root(const Skeleton& skeleton, const Clip& clip) {
  int best = -1;
  double best_spread = 1e-12;
  for (int j = 0; j < clip.joint_count && j < skeleton.size(); ++j) {
    if (skeleton.joints[j].end_site) continue;
    glm::dvec3 mean(0.0);
    for (int f = 0; f < clip.frame_count; ++f) mean += glm::dvec3(clip.translation(f, j));
    mean /= std::max(1, clip.frame_count);
    double spread = 0.0;
    for (int f = 0; f < clip.frame_count; ++f) {
      const glm::dvec3 d = glm::dvec3(clip.translation(f, j)) - mean;
      spread += glm::dot(d, d);
    }
    if (spread > best_spread * 1.0001) {
      best = j;
      best_spread = spread;
    }
  }
  return best;
}

Status validate(const Skeleton& skeleton, const Clip& clip) {
  const auto bad = [](std::string what) { return Status(StatusCode::kInvalidArgument, std::move(what)); };
  if (clip.joint_count != skeleton.size())
    return bad("clip has " + std::to_string(clip.joint_count) + " joints, skeleton has " +
           std::to_string(skeleton.size()));
  const size_t keys = static_cast<size_t>(clip.frame_count) * clip.joint_count;
  if (clip.rotations.size() != keys || clip.translations.size() != keys)
    return bad("clip key arrays do not match frame_count * joint_count");
  if (!clip.scales.empty() && clip.scales.size() != keys)
    return bad("clip scales do not match frame_count * joint_count");
  if (clip.weight_count < 0 ||
      clip.weights.size() != static_cast<size_t>(clip.frame_count) * static_cast<size_t>(std::max(0, clip.weight_count)))
    return bad("clip morph weights do not match frame_count * weight_count");
  for (const MorphTrack& t : clip.morph_tracks)
    if (t.joint < 0 || t.joint >= clip.joint_count || t.first < 0 || t.count < 0 || t.first + t.count > clip.weight_count)
      return bad("a morph track of the clip points outside its joints or weights");
  // Component by component: a sum of huge finite values would overflow and look infinite.
  const auto finite = [](const auto& v) {
    for (int c = 0; c < static_cast<int>(v.length()); ++c)
      if (!std::isfinite(v[c])) return false;
    return true;
  };
  for (size_t i = 0; i < clip.scales.size(); ++i)
    if (!finite(clip.scales[i]))
      return bad("frame " + std::to_string(i / clip.joint_count) + ", joint '" +
             skeleton.joints[i % clip.joint_count].name + "' has a scale that is not finite");
  for (size_t i = 0; i < clip.weights.size(); ++i)
    if (!std::isfinite(clip.weights[i]))
      return bad("frame " + std::to_string(i / clip.weight_count) + " has a morph weight that is not finite");
  for (int f = 0; f < clip.frame_count; ++f)
    for (int j = 0; j < clip.joint_count; ++j) {
      const glm::quat& q = clip.rotation(f, j);
      const glm::vec3& t = clip.translation(f, j);
      if (!finite(q) || !finite(t))
        return bad("frame " + std::to_string(f) + ", joint '" + skeleton.joints[j].name +
               "' is not finite");
      if (!(glm::dot(q, q) > 1e-12f))
        return bad("frame " + std::to_string(f) + ", joint '" + skeleton.joints[j].name +
               "' has a zero rotation");
    }
  return {};
}

}  // namespace toonamp
