#include "toonamp/skeleton/skeleton.h"

namespace toonamp {

int Skeleton::find(std::string_view name) const {
  for (size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == name) return static_cast<int>(i);
  return -1;
}

Status validate(const Skeleton& skeleton) {
  for (int j = 0; j < skeleton.size(); ++j) {
    const int p = skeleton.joints[j].parent;
    if (p < -1 || p >= j)
      return {StatusCode::kInvalidArgument, "joint " + std::to_string(j) + " ('" + skeleton.joints[j].name +
                                                "') has parent " + std::to_string(p) + ", which is not an earlier joint"};
    if (p >= 0 && skeleton.joints[p].end_site)
      return {StatusCode::kInvalidArgument, "joint '" + skeleton.joints[j].name + "' hangs below an End Site"};
  }
  return {};
}

std::vector<int> chain_to_root(const Skeleton& skeleton, int joint) {
  std::vector<int> chain;
  for (int j = joint; j >= 0; j = skeleton.joints[j].parent) chain.push_back(j);
  return chain;
}

}  // namespace toonamp
