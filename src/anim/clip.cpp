// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/anim/clip.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "kinema/core/format.h"

namespace kinema::anim {

Result<Clip> Clip::build(const RawClip& raw) {
  Clip clip;
  clip.name_ = raw.name;
  clip.offsets_.push_back(0);
  double end = 0.0;
  for (std::size_t i = 0; i < raw.channels.size(); ++i) {
    const RawChannel& ch = raw.channels[i];
    const std::string where = "channels[" + std::to_string(i) + "] (" +
                              (ch.target.node.empty() ? "node " + std::to_string(ch.target.node_index) : ch.target.node) +
                              "/" + ch.target.property + ")";
    if (ch.target.property.empty()) return fail(where + ": the target has no property");
    for (std::size_t j = 0; j < i; ++j) {
      if (raw.channels[j].target == ch.target) {
        return fail(where + ": channels[" + std::to_string(j) + "] animates the same target");
      }
    }
    auto track = Track::build(ch.track);
    if (!track) return tl::unexpected(track.error().within(where));
    end = std::max(end, track->end_time());
    clip.offsets_.push_back(clip.offsets_.back() + static_cast<std::size_t>(track->components()));
    clip.tracks_.push_back(std::move(*track));
    clip.targets_.push_back(ch.target);
  }
  if (raw.duration >= 0.0 && !std::isfinite(raw.duration)) return fail("duration: not a finite number");
  clip.duration_ = raw.duration >= 0.0 ? raw.duration : end;
  for (std::size_t i = 0; i < raw.markers.size(); ++i) {
    if (!std::isfinite(raw.markers[i].time)) {
      return fail("markers[" + std::to_string(i) + "].time: expected a finite number, found " + to_text(raw.markers[i].time));
    }
  }
  // Tracks of at most 4 components with plain segments go into blocks of 4 of the same size.
  std::vector<std::uint32_t> blocked;
  for (std::size_t i = 0; i < clip.tracks_.size(); ++i) {
    const Track& track = clip.tracks_[i];
    bool plain = false;
    for (std::size_t s = 0; s < track.segment_count() && !plain; ++s) {
      HotSegment h;
      track.make_hot(static_cast<std::uint32_t>(s), h);
      plain = h.start <= h.end;
    }
    (plain ? blocked : clip.unblocked_).push_back(static_cast<std::uint32_t>(i));
  }
  std::stable_sort(blocked.begin(), blocked.end(), [&](std::uint32_t a, std::uint32_t b) {
    return clip.tracks_[a].components() < clip.tracks_[b].components();
  });
  clip.lane_of_track_.assign(clip.tracks_.size(), static_cast<std::uint32_t>(-1));
  for (std::size_t k = 0; k < blocked.size();) {
    const int comps = clip.tracks_[blocked[k]].components();
    clip.block_components_.push_back(static_cast<std::uint8_t>(comps));
    for (int lane = 0; lane < 4; ++lane) {
      if (k < blocked.size() && clip.tracks_[blocked[k]].components() == comps) {
        clip.lane_of_track_[blocked[k]] = static_cast<std::uint32_t>(clip.lane_track_.size());
        clip.lane_track_.push_back(blocked[k++]);
      } else {
        clip.lane_track_.push_back(static_cast<std::uint32_t>(-1));
      }
    }
  }
  for (std::size_t k = 0; k < clip.block_components_.size(); ++k) {
    bool contiguous = true;
    for (int lane = 0; lane < 4; ++lane) {
      const std::uint32_t track = clip.lane_track_[4 * k + static_cast<std::size_t>(lane)];
      clip.lane_offset_.push_back(track == static_cast<std::uint32_t>(-1) ? -1 : static_cast<std::int64_t>(clip.offsets_[track]));
      contiguous &= track != static_cast<std::uint32_t>(-1) &&
                    clip.lane_offset_.back() == clip.lane_offset_[4 * k] + lane * clip.block_components_[k];
    }
    clip.block_contiguous_.push_back(contiguous ? 1 : 0);
  }
  std::size_t base = 0;
  std::size_t blocked_segments = 0;
  for (std::size_t i = 0; i < clip.tracks_.size(); ++i) {
    clip.record_base_.push_back(base);
    base += clip.tracks_[i].segment_count();
    if (clip.lane_of_track_[i] != static_cast<std::uint32_t>(-1)) blocked_segments += clip.tracks_[i].segment_count();
  }
  // By start time, ties in track and segment order. The records are about 100 bytes and a long
  // capture has tens of thousands, so the sort moves 16-byte keys and each record is made once, in
  // its place.
  struct Key {
    double start;
    std::uint32_t track, segment;
  };
  std::vector<Key> order;
  order.reserve(blocked_segments);
  for (std::size_t i = 0; i < clip.tracks_.size(); ++i) {
    const Track& track = clip.tracks_[i];
    if (clip.lane_of_track_[i] == static_cast<std::uint32_t>(-1)) continue;
    for (std::size_t s = 0; s < track.segment_count(); ++s) {
      HotSegment h;
      track.make_hot(static_cast<std::uint32_t>(s), h);
      if (h.start <= h.end) order.push_back({h.start, static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(s)});
    }
  }
  std::stable_sort(order.begin(), order.end(), [](const Key& a, const Key& b) { return a.start < b.start; });
  clip.records_.resize(order.size());
  for (std::size_t r = 0; r < order.size(); ++r) {
    HotSegment& h = clip.records_[r];
    clip.tracks_[order[r].track].make_hot(order[r].segment, h);
    h.track = order[r].track;
  }
  clip.record_of_.assign(base, static_cast<std::uint32_t>(-1));
  for (std::size_t r = 0; r < clip.records_.size(); ++r) {
    const HotSegment& h = clip.records_[r];
    clip.record_of_[clip.record_base_[h.track] + h.segment] = static_cast<std::uint32_t>(r);
  }
  clip.markers_ = raw.markers;
  std::stable_sort(clip.markers_.begin(), clip.markers_.end(), [](const Marker& a, const Marker& b) { return a.time < b.time; });
  return clip;
}

void Clip::sample(double t, std::span<float> out) const noexcept {
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    tracks_[i].sample(t, out.subspan(offsets_[i], offsets_[i + 1] - offsets_[i]));
  }
}

namespace {

// GCC/clang vector extensions: SSE natively, SIMD128 in wasm, the same lane arithmetic on both.
using F4 = float __attribute__((vector_size(16)));
using U4 = std::uint32_t __attribute__((vector_size(16)));
using F2 = float __attribute__((vector_size(8)));
using D2 = double __attribute__((vector_size(16)));

template <class V, class T>
V load(const T* p) noexcept {
  V v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

constexpr std::uint32_t kAll = 0xffffffffu;

// Two-input lane shuffles: GCC and clang spell them differently.
#if defined(__clang__)
#define KINEMA_SHUFFLE(a, b, i, j, k, l) __builtin_shufflevector(a, b, i, j, k, l)
#else
#define KINEMA_SHUFFLE(a, b, i, j, k, l) __builtin_shuffle(a, b, U4{i, j, k, l})
#endif

// Four vec3 results held as x, y and z vectors, stored as 12 consecutive floats (x0 y0 z0 x1 ...).
inline void store_vec3x4(float* d, F4 x, F4 y, F4 z) noexcept {
  const F4 xy = KINEMA_SHUFFLE(x, y, 0, 4, 1, 5);        // x0 y0 x1 y1
  const F4 out0 = KINEMA_SHUFFLE(xy, z, 0, 1, 4, 2);     // x0 y0 z0 x1
  const F4 yz = KINEMA_SHUFFLE(y, z, 1, 5, 2, 6);        // y1 z1 y2 z2
  const F4 out1 = KINEMA_SHUFFLE(yz, x, 0, 1, 6, 2);     // y1 z1 x2 y2
  const F4 xy3 = KINEMA_SHUFFLE(x, y, 3, 7, 3, 7);       // x3 y3 x3 y3
  const F4 out2 = KINEMA_SHUFFLE(z, xy3, 2, 4, 5, 3);    // z2 x3 y3 z3
  std::memcpy(d, &out0, 16);
  std::memcpy(d + 4, &out1, 16);
  std::memcpy(d + 8, &out2, 16);
}

// slerp_sin (track.h) on four lanes, the same operations.
F4 slerp_sin4(F4 x) noexcept {
  const F4 x2 = x * x;
  return x * (1.0F + x2 * (-1.0F / 6.0F + x2 * (1.0F / 120.0F + x2 * (-1.0F / 5040.0F + x2 * (1.0F / 362880.0F + x2 * (-1.0F / 39916800.0F))))));
}

void put(HotBlock& block, int lane, const HotSegment& h, int comps) noexcept {
  block.start[lane] = h.start;
  block.end[lane] = h.end;
  block.latest_start = std::max(std::max(block.start[0], block.start[1]), std::max(block.start[2], block.start[3]));
  block.earliest_end = std::min(std::min(block.end[0], block.end[1]), std::min(block.end[2], block.end[3]));
  block.inv_dt[lane] = h.inv_dt;
  block.cubic[lane] = h.kind == 3 ? kAll : 0u;
  block.linear[lane] = h.kind == 2 ? kAll : 0u;
  block.constant[lane] = h.kind == 1 ? kAll : 0u;
  block.slerp[lane] = h.kind == 4 ? kAll : 0u;
  block.omega[lane] = h.omega;
  block.inv_sin[lane] = h.inv_sin;
  block.normalise[lane] = h.normalise != 0;
  // Only the values the lane's weights use: a line's and an arc's inner weights are zero, a
  // constant's last is, and zero times a stale (finite) value adds nothing.
  if (h.kind == 3) {
    for (int c = 0; c < comps; ++c)
      for (int j = 0; j < 4; ++j) block.p[c][j][lane] = h.p[4 * c + j];
  } else {
    for (int c = 0; c < comps; ++c) {
      block.p[c][0][lane] = h.p[4 * c];
      block.p[c][3][lane] = h.p[4 * c + 3];
    }
  }
}

}  // namespace

void Clip::restart(double t, ClipCursor& cursor) const noexcept {
  cursor.tracks.assign(tracks_.size(), TrackCursor{});
  cursor.blocks.assign(block_components_.size(), HotBlock{});
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    const Track& track = tracks_[i];
    const std::uint32_t lane = lane_of_track_[i];
    if (lane == static_cast<std::uint32_t>(-1) || !(t >= track.start_time() && t < track.end_time())) continue;
    const auto times = track.key_times();
    const auto s = static_cast<std::size_t>(std::upper_bound(times.begin(), times.end(), t) - times.begin()) - 1;
    cursor.tracks[i].segment = static_cast<std::uint32_t>(s);
    const std::uint32_t r = record_of_[record_base_[i] + s];
    if (r != static_cast<std::uint32_t>(-1)) put(cursor.blocks[lane / 4], static_cast<int>(lane % 4), records_[r], track.components());
  }
  cursor.next = static_cast<std::size_t>(
      std::upper_bound(records_.begin(), records_.end(), t, [](double x, const HotSegment& h) { return x < h.start; }) -
      records_.begin());
}

void Clip::sample(double t, ClipCursor& cursor, std::span<float> out) const noexcept {
  if (cursor.next == static_cast<std::size_t>(-1) || !(t >= cursor.last) || cursor.blocks.size() != block_components_.size() ||
      cursor.tracks.size() != tracks_.size()) {
    restart(t, cursor);
  } else {
    // Take every segment that has started by t, in time order (each lane keeps its latest).
    const std::size_t end = records_.size();
    std::size_t next = cursor.next;
    while (next < end && records_[next].start <= t) {
      const HotSegment& r = records_[next++];
      const std::uint32_t lane = lane_of_track_[r.track];
      put(cursor.blocks[lane / 4], static_cast<int>(lane % 4), r, r.components);
    }
    cursor.next = next;
  }
  cursor.last = t;
  float* o = out.data();
  const std::size_t blocks = block_components_.size();
  for (std::size_t k = 0; k < blocks; ++k) {
    const HotBlock& b = cursor.blocks[k];
    // Which lanes are inside their segment, and each lane's u: the same arithmetic as
    // Track::evaluate (double, then float), two lanes per instruction.
    const D2 tt = {t, t};
    const D2 start01 = load<D2>(b.start), start23 = load<D2>(b.start + 2);
    const bool all = t >= b.latest_start && t < b.earliest_end;
    const F2 u01 = __builtin_convertvector((tt - start01) * load<D2>(b.inv_dt), F2);
    const F2 u23 = __builtin_convertvector((tt - start23) * load<D2>(b.inv_dt + 2), F2);
    const F4 u = {u01[0], u01[1], u23[0], u23[1]};
    const F4 a = 1.0F - u;
    const int comps = block_components_[k];
    F4 b0, b1, b2, b3;
    bool line = false;
    if ((b.linear[0] & b.linear[1] & b.linear[2] & b.linear[3]) == kAll) {
      line = true;  // four straight lines: a p0 + u p3, exactly Track::evaluate's formula
      b0 = a;
      b1 = b2 = F4{0.0F, 0.0F, 0.0F, 0.0F};
      b3 = u;
    } else if ((b.slerp[0] & b.slerp[1] & b.slerp[2] & b.slerp[3]) == kAll) {
      line = true;  // four great arcs: the same two-term sum with sine weights
      const F4 om = load<F4>(b.omega), isn = load<F4>(b.inv_sin);
      b0 = slerp_sin4(a * om) * isn;
      b1 = b2 = F4{0.0F, 0.0F, 0.0F, 0.0F};
      b3 = slerp_sin4(u * om) * isn;
    } else if ((b.cubic[0] & b.cubic[1] & b.cubic[2] & b.cubic[3]) == kAll) {
      b0 = a * a * a;
      b1 = 3.0F * a * a * u;
      b2 = 3.0F * a * u * u;
      b3 = u * u * u;
    } else {
      const F4 one = {1.0F, 1.0F, 1.0F, 1.0F};
      const U4 mc = load<U4>(b.cubic), ml = load<U4>(b.linear), mk = load<U4>(b.constant), ms = load<U4>(b.slerp);
      // Weights per lane: the cubic's Bernstein weights, (1 - u, 0, 0, u) for a line, (1, 0, 0, 0)
      // for a constant, (sin((1 - u) w) / sin w, 0, 0, sin(u w) / sin w) for a slerp.
      F4 s0 = {0.0F, 0.0F, 0.0F, 0.0F}, s1 = s0;
      if (b.slerp[0] | b.slerp[1] | b.slerp[2] | b.slerp[3]) {
        const F4 om = load<F4>(b.omega), isn = load<F4>(b.inv_sin);
        s0 = slerp_sin4(a * om) * isn;
        s1 = slerp_sin4(u * om) * isn;
      }
      b0 = (F4)(((U4)(a * a * a) & mc) | ((U4)a & ml) | ((U4)one & mk) | ((U4)s0 & ms));
      b1 = (F4)((U4)(3.0F * a * a * u) & mc);
      b2 = (F4)((U4)(3.0F * a * u * u) & mc);
      b3 = (F4)(((U4)(u * u * u) & mc) | ((U4)u & ml) | ((U4)s1 & ms));
    }
    const auto component = [&](int c) {
      if (line) return b0 * load<F4>(b.p[c][0]) + b3 * load<F4>(b.p[c][3]);
      return b0 * load<F4>(b.p[c][0]) + b1 * load<F4>(b.p[c][1]) + b2 * load<F4>(b.p[c][2]) + b3 * load<F4>(b.p[c][3]);
    };
    const std::int64_t* dst_of = &lane_offset_[4 * k];
    if (all && comps == 3 && block_contiguous_[k] != 0) {
      // Four consecutive vec3 targets: twelve floats in a row, transposed in registers.
      store_vec3x4(o + dst_of[0], component(0), component(1), component(2));
      continue;
    }
    alignas(16) float r[4][4];
    for (int c = 0; c < comps; ++c) {
      const F4 v = component(c);
      std::memcpy(r[c], &v, sizeof v);
    }
    if (comps == 4 && (b.normalise[0] | b.normalise[1] | b.normalise[2] | b.normalise[3])) {
      // As Track::finish: one normalisation, in the same order of operations (IEEE sqrt and division
      // give the same bits in a lane as in a scalar).
      const F4 x = load<F4>(r[0]), y = load<F4>(r[1]), z = load<F4>(r[2]), w = load<F4>(r[3]);
      alignas(16) float len[4];
      const F4 len2 = ((x * x + y * y) + z * z) + w * w;
      std::memcpy(len, &len2, sizeof len);
      for (float& v : len) v = std::sqrt(v);
      for (int l = 0; l < 4; ++l) {
        if (!b.normalise[l] || !(len[l] > 0.0F)) continue;
        for (int c = 0; c < 4; ++c) r[c][l] /= len[l];
      }
    }
    bool hit[4];
    for (int l = 0; l < 4; ++l) hit[l] = t >= b.start[l] && t < b.end[l];
    for (int l = 0; l < 4; ++l) {
      if (dst_of[l] < 0) continue;
      float* dst = o + dst_of[l];
      if (hit[l]) {
        for (int c = 0; c < comps; ++c) dst[c] = r[c][l];
      } else {
        const std::uint32_t track = lane_track_[4 * k + static_cast<std::size_t>(l)];
        tracks_[track].sample(t, cursor.tracks[track], std::span<float>(dst, static_cast<std::size_t>(comps)));
      }
    }
  }
  for (std::uint32_t track : unblocked_) {
    tracks_[track].sample(t, cursor.tracks[track], std::span<float>(o + offsets_[track], offsets_[track + 1] - offsets_[track]));
  }
}

int Clip::find(const std::string& node, const std::string& property) const noexcept {
  for (std::size_t i = 0; i < targets_.size(); ++i) {
    if (targets_[i].node == node && targets_[i].property == property) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace kinema::anim
