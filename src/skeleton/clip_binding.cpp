// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/skeleton/clip_binding.h"

#include <algorithm>

namespace kinema::skeleton {

void ClipBinding::add(const Skeleton& skeleton, const anim::Target& target, std::size_t offset, int components) {
  int joint = skeleton.find_node(target.node_index);
  if (joint < 0) joint = skeleton.find(target.node);
  int channel = -1;
  if (target.property == "translation" && components == 3) channel = 0;
  else if (target.property == "rotation" && components == 4) channel = 1;
  else if (target.property == "scale" && components == 3) channel = 2;
  if (joint < 0 || channel < 0) {
    unbound_.push_back(target);
    return;
  }
  entries_.push_back(Entry{static_cast<std::uint32_t>(offset), static_cast<std::uint32_t>(joint), static_cast<std::uint8_t>(channel)});
}

ClipBinding ClipBinding::bind(const Skeleton& skeleton, const anim::Clip& clip) {
  ClipBinding b;
  for (std::size_t i = 0; i < clip.track_count(); ++i) b.add(skeleton, clip.target(i), clip.offset(i), clip.track(i).components());
  // Joint order: the pose's arrays are then written front to back.
  std::stable_sort(b.entries_.begin(), b.entries_.end(), [](const Entry& x, const Entry& y) { return x.joint < y.joint; });
  return b;
}

ClipBinding ClipBinding::bind(const Skeleton& skeleton, const anim::Mixer& mixer) {
  ClipBinding b;
  for (std::size_t i = 0; i < mixer.slot_count(); ++i) b.add(skeleton, mixer.slot_target(i), mixer.slot_offset(i), mixer.slot_components(i));
  std::stable_sort(b.entries_.begin(), b.entries_.end(), [](const Entry& x, const Entry& y) { return x.joint < y.joint; });
  return b;
}

void ClipBinding::apply(std::span<const float> values, Pose& pose) const noexcept {
  for (const Entry& e : entries_) {
    const float* v = values.data() + e.offset;
    switch (e.channel) {
      case 0: pose.translation[e.joint] = glm::vec3(v[0], v[1], v[2]); break;
      case 1: pose.rotation[e.joint] = glm::quat(v[3], v[0], v[1], v[2]); break;  // stored (x, y, z, w)
      default: pose.scale[e.joint] = glm::vec3(v[0], v[1], v[2]); break;
    }
  }
}

ClipSampler::ClipSampler(const Skeleton& skeleton, const anim::Clip& clip)
    : skeleton_(&skeleton), clip_(&clip), binding_(ClipBinding::bind(skeleton, clip)), cursor_(clip.make_cursor()),
      values_(clip.value_count(), 0.0F) {}

void ClipSampler::sample(double t, Pose& out) {
  clip_->sample(t, cursor_, values_);
  const Pose& rest = skeleton_->rest_pose();
  out.translation.assign(rest.translation.begin(), rest.translation.end());
  out.rotation.assign(rest.rotation.begin(), rest.rotation.end());
  out.scale.assign(rest.scale.begin(), rest.scale.end());
  binding_.apply(values_, out);
}

}  // namespace kinema::skeleton
