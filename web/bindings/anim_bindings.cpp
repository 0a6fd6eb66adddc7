// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// embind bindings of the anim module for the studio's graph editor. An AnimClip holds one editable
// clip (the RawClip, in Kinema's JSON format) and its compiled Clip; edits change the RawClip and
// rebuild. Sampling the whole clip writes every target into one Float32Array view over wasm memory
// (one boundary crossing per frame). Views go stale when memory grows: use them at once.
#include <emscripten/bind.h>
#include <emscripten/val.h>

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "kinema/anim/clip_json.h"
#include "kinema/anim/gltf.h"
#include "kinema/anim/rotation.h"
#include "views.h"

namespace kinema::web {
namespace {

using namespace kinema::anim;

emscripten::val view(const std::vector<float>& v) { return emscripten::val(emscripten::typed_memory_view(v.size(), v.data())); }
emscripten::val view(const std::vector<double>& v) { return emscripten::val(emscripten::typed_memory_view(v.size(), v.data())); }

class AnimClip {
 public:
  /// Reads a clip from JSON text; '' or the error (the previous clip stays).
  std::string load(const std::string& text) {
    auto raw = clip_from_json_text(text);
    if (!raw) return raw.error().message;
    return adopt(std::move(*raw));
  }
  std::string to_json() const { return clip_to_json(raw_).dump(2) + "\n"; }
  std::string name() const { return raw_.name; }
  double duration() const { return clip_.duration(); }
  int track_count() const { return static_cast<int>(clip_.track_count()); }
  std::string track_node(int i) const { return clip_.target(idx(i)).node; }
  int track_node_index(int i) const { return clip_.target(idx(i)).node_index; }
  std::string track_property(int i) const { return clip_.target(idx(i)).property; }
  std::string track_type(int i) const { return to_string(clip_.track(idx(i)).type()); }
  int track_components(int i) const { return clip_.track(idx(i)).components(); }
  int track_offset(int i) const { return static_cast<int>(clip_.offset(idx(i))); }
  int value_count() const { return static_cast<int>(clip_.value_count()); }
  int key_count(int i) const { return static_cast<int>(raw_.channels[idx(i)].track.keys.size()); }

  /// Every target at time t, forward playback with cursors: a Float32Array of value_count().
  emscripten::val sample(double t) {
    values_.resize(clip_.value_count());
    clip_.sample(t, cursor_, values_);
    return view(values_);
  }
  /// n values of component c of track i, evenly spaced over [t0, t1] (for drawing its curve).
  emscripten::val curve(int i, int c, double t0, double t1, int n) {
    const Track& track = clip_.track(idx(i));
    curve_.assign(static_cast<std::size_t>(std::max(n, 2)), 0.0F);
    std::vector<float> v(static_cast<std::size_t>(track.components()));
    for (std::size_t k = 0; k < curve_.size(); ++k) {
      track.sample(t0 + (t1 - t0) * static_cast<double>(k) / static_cast<double>(curve_.size() - 1), v);
      curve_[k] = v[static_cast<std::size_t>(c)];
    }
    return view(curve_);
  }
  /// Per key of track i: its time, then its components (as written in the clip).
  emscripten::val keys(int i) {
    const RawTrack& t = raw_.channels[idx(i)].track;
    keys_.clear();
    for (const RawKey& k : t.keys) {
      keys_.push_back(k.time);
      keys_.insert(keys_.end(), k.value.begin(), k.value.end());
    }
    return view(keys_);
  }
  /// Per key of track i, component c: left handle time, value, right handle time, value (resolved).
  emscripten::val handles(int i, int c) {
    const Track& track = clip_.track(idx(i));
    keys_.clear();
    for (std::size_t k = 0; k < track.key_count(); ++k) {
      const auto [l, r] = track.handles(k, c);
      keys_.insert(keys_.end(), {l.time, l.value, r.time, r.value});
    }
    return view(keys_);
  }
  std::string key_interpolation(int i, int k) const { return to_string(key(i, k).interpolation); }
  std::string key_easing(int i, int k) const { return to_string(key(i, k).easing); }
  std::string key_handle_type(int i, int k, int side) const { return to_string(side == 0 ? key(i, k).left_type : key(i, k).right_type); }

  /// Edits; each returns '' or the error (and then changes nothing).
  std::string set_key(int i, int k, double time, int c, double value) {
    return edit([&](RawClip& r) {
      RawKey& key = r.channels[idx(i)].track.keys[static_cast<std::size_t>(k)];
      key.time = time;
      if (c >= 0 && c < static_cast<int>(key.value.size())) key.value[static_cast<std::size_t>(c)] = value;
      // A key dragged past its neighbours is moved to its place in time.
      auto& keys = r.channels[idx(i)].track.keys;
      std::stable_sort(keys.begin(), keys.end(), [](const RawKey& a, const RawKey& b) { return a.time < b.time; });
    });
  }
  std::string set_interpolation(int i, int k, const std::string& name) {
    const auto mode = interpolation_from_string(name);
    if (!mode) return "unknown interpolation " + name;
    return edit([&](RawClip& r) {
      RawKey& key = r.channels[idx(i)].track.keys[static_cast<std::size_t>(k)];
      key.interpolation = *mode;
      const std::size_t n = key.value.size();
      if ((*mode == Interpolation::Hermite || *mode == Interpolation::CubicSpline)) {
        // Tangents from the neighbours, as Catmull-Rom would choose them, as a starting point.
        auto& keys = r.channels[idx(i)].track.keys;
        for (std::size_t j : {static_cast<std::size_t>(k), static_cast<std::size_t>(k) + 1}) {
          if (j >= keys.size()) continue;
          const std::size_t a = j > 0 ? j - 1 : j, b = j + 1 < keys.size() ? j + 1 : j;
          const double dt = keys[b].time - keys[a].time;
          for (auto* tan : {&keys[j].in_tangent, &keys[j].out_tangent}) {
            if (tan->size() == n) continue;
            tan->assign(n, 0.0);
            for (std::size_t c = 0; c < n; ++c) (*tan)[c] = dt > 0 ? (keys[b].value[c] - keys[a].value[c]) / dt : 0.0;
          }
        }
      }
    });
  }
  std::string set_easing(int i, int k, const std::string& name) {
    const auto e = ease_from_string(name);
    if (!e) return "unknown easing " + name;
    return edit([&](RawClip& r) { r.channels[idx(i)].track.keys[static_cast<std::size_t>(k)].easing = *e; });
  }
  std::string set_handle_type(int i, int k, int side, const std::string& name) {
    const auto h = handle_type_from_string(name);
    if (!h) return "unknown handle type " + name;
    return edit([&](RawClip& r) {
      RawKey& key = r.channels[idx(i)].track.keys[static_cast<std::size_t>(k)];
      const Track& built = clip_.track(idx(i));
      auto& given = side == 0 ? key.left_handle : key.right_handle;
      if ((*h == HandleType::Free || *h == HandleType::Aligned) && given.size() != key.value.size()) {
        given.clear();
        for (int c = 0; c < static_cast<int>(key.value.size()); ++c) {
          const auto [l, rr] = built.handles(static_cast<std::size_t>(k), c);
          given.push_back(side == 0 ? l : rr);
        }
      }
      (side == 0 ? key.left_type : key.right_type) = *h;
    });
  }
  /// Moves a Bezier handle of key k, component c, side 0 (left) or 1 (right); makes it free.
  std::string set_handle(int i, int k, int c, int side, double time, double value) {
    return edit([&](RawClip& r) {
      RawKey& key = r.channels[idx(i)].track.keys[static_cast<std::size_t>(k)];
      const Track& built = clip_.track(idx(i));
      for (int s = 0; s < 2; ++s) {
        auto& given = s == 0 ? key.left_handle : key.right_handle;
        if (given.size() != key.value.size()) {
          given.clear();
          for (int cc = 0; cc < static_cast<int>(key.value.size()); ++cc) {
            const auto [l, rr] = built.handles(static_cast<std::size_t>(k), cc);
            given.push_back(s == 0 ? l : rr);
          }
        }
      }
      auto& mine = side == 0 ? key.left_handle : key.right_handle;
      mine[static_cast<std::size_t>(c)] = Handle{time, value};
      HandleType& type = side == 0 ? key.left_type : key.right_type;
      HandleType& other = side == 0 ? key.right_type : key.left_type;
      if (type != HandleType::Aligned) type = HandleType::Free;
      if (other != HandleType::Aligned && other != HandleType::Free) other = HandleType::Free;
    });
  }
  /// A key at time t on track i with the track's value there.
  std::string add_key(int i, double t) {
    return edit([&](RawClip& r) {
      auto& keys = r.channels[idx(i)].track.keys;
      const Track& built = clip_.track(idx(i));
      std::vector<float> v(static_cast<std::size_t>(built.components()));
      built.sample(t, v);
      RawKey key;
      key.time = t;
      key.value.assign(v.begin(), v.end());
      auto it = std::upper_bound(keys.begin(), keys.end(), t, [](double x, const RawKey& k) { return x < k.time; });
      if (it != keys.begin()) key.interpolation = std::prev(it)->interpolation;
      keys.insert(it, key);
    });
  }
  std::string remove_key(int i, int k) {
    return edit([&](RawClip& r) {
      auto& keys = r.channels[idx(i)].track.keys;
      keys.erase(keys.begin() + k);
    });
  }
  std::string set_extrapolation(int i, const std::string& before, const std::string& after) {
    const auto b = extrapolation_from_string(before), a = extrapolation_from_string(after);
    if (!b || !a) return "unknown extrapolation";
    return edit([&](RawClip& r) {
      r.channels[idx(i)].track.before = *b;
      r.channels[idx(i)].track.after = *a;
    });
  }
  int marker_count() const { return static_cast<int>(clip_.markers().size()); }
  double marker_time(int m) const { return clip_.markers()[static_cast<std::size_t>(m)].time; }
  std::string marker_name(int m) const { return clip_.markers()[static_cast<std::size_t>(m)].name; }
  /// The clip as a binary glTF (.glb), for download; empty on failure.
  emscripten::val gltf() {
    auto bytes = gltf_bytes(std::span<const RawClip>(&raw_, 1), GltfExportOptions{60.0, true});
    glb_ = bytes ? *bytes : std::string();
    return emscripten::val(emscripten::typed_memory_view(glb_.size(), reinterpret_cast<const std::uint8_t*>(glb_.data())));
  }

 private:
  std::size_t idx(int i) const { return static_cast<std::size_t>(i); }
  const RawKey& key(int i, int k) const { return raw_.channels[idx(i)].track.keys[static_cast<std::size_t>(k)]; }

  std::string adopt(RawClip raw) {
    auto clip = Clip::build(raw);
    if (!clip) return clip.error().message;
    raw_ = std::move(raw);
    clip_ = std::move(*clip);
    cursor_ = clip_.make_cursor();
    return "";
  }
  template <class F>
  std::string edit(F&& change) {
    RawClip copy = raw_;
    change(copy);
    return adopt(std::move(copy));
  }

  RawClip raw_;
  Clip clip_;
  ClipCursor cursor_;
  std::vector<float> values_, curve_;
  std::vector<double> keys_;
  std::string glb_;
};

/// A glTF file's animations, each as a clip in Kinema's JSON format (for AnimClip.load).
class AnimGltf {
 public:
  /// Reads the file (its bytes, a Uint8Array); other files it names (a .bin) are given first with
  /// add_file. '' or the error.
  std::string load(const std::string& name, const emscripten::val& bytes) {
    const auto data = bytes_of(bytes);
    auto file = read_gltf_from_memory(name, data, files_);
    if (!file) return file.error().message;
    file_ = std::move(*file);
    return "";
  }
  void add_file(const std::string& uri, const emscripten::val& bytes) { files_[uri] = bytes_of(bytes); }
  int clip_count() const { return static_cast<int>(file_.clips.size()); }
  std::string clip_name(int i) const { return file_.clips[static_cast<std::size_t>(i)].name; }
  std::string clip_json(int i) const { return clip_to_json(file_.clips[static_cast<std::size_t>(i)]).dump(); }
  int node_count() const { return static_cast<int>(file_.nodes.size()); }
  std::string warnings() const {
    std::string s;
    for (const auto& w : file_.warnings) s += w + "\n";
    return s;
  }

 private:
  std::map<std::string, std::vector<std::uint8_t>> files_;
  GltfAnimations file_;
};

/// three.js's Quaternion.setFromEuler, for the binding tests: [x, y, z, w].
emscripten::val quat_from_euler_xyzw(double x, double y, double z, const std::string& order) {
  const auto o = euler_order_from_string(order);
  const Quat q = quat_from_euler(Vec3(x, y, z), o.value_or(EulerOrder::XYZ));
  emscripten::val out = emscripten::val::array();
  out.call<void>("push", q.x, q.y, q.z, q.w);
  return out;
}

double ease_value(const std::string& name, double x) {
  const auto e = ease_from_string(name);
  return e ? ease(*e, x) : -1.0;
}

double css_steps(double x, int n, int position) { return steps(x, n, static_cast<StepPosition>(position)); }

}  // namespace

EMSCRIPTEN_BINDINGS(kinema_anim) {
  using emscripten::class_;
  class_<AnimClip>("AnimClip")
      .constructor<>()
      .function("load", &AnimClip::load)
      .function("toJson", &AnimClip::to_json)
      .function("name", &AnimClip::name)
      .function("duration", &AnimClip::duration)
      .function("trackCount", &AnimClip::track_count)
      .function("trackNode", &AnimClip::track_node)
      .function("trackNodeIndex", &AnimClip::track_node_index)
      .function("trackProperty", &AnimClip::track_property)
      .function("trackType", &AnimClip::track_type)
      .function("trackComponents", &AnimClip::track_components)
      .function("trackOffset", &AnimClip::track_offset)
      .function("valueCount", &AnimClip::value_count)
      .function("keyCount", &AnimClip::key_count)
      .function("sample", &AnimClip::sample)
      .function("curve", &AnimClip::curve)
      .function("keys", &AnimClip::keys)
      .function("handles", &AnimClip::handles)
      .function("keyInterpolation", &AnimClip::key_interpolation)
      .function("keyEasing", &AnimClip::key_easing)
      .function("keyHandleType", &AnimClip::key_handle_type)
      .function("setKey", &AnimClip::set_key)
      .function("setInterpolation", &AnimClip::set_interpolation)
      .function("setEasing", &AnimClip::set_easing)
      .function("setHandleType", &AnimClip::set_handle_type)
      .function("setHandle", &AnimClip::set_handle)
      .function("addKey", &AnimClip::add_key)
      .function("removeKey", &AnimClip::remove_key)
      .function("setExtrapolation", &AnimClip::set_extrapolation)
      .function("markerCount", &AnimClip::marker_count)
      .function("markerTime", &AnimClip::marker_time)
      .function("markerName", &AnimClip::marker_name)
      .function("gltf", &AnimClip::gltf);
  class_<AnimGltf>("AnimGltf")
      .constructor<>()
      .function("load", &AnimGltf::load)
      .function("addFile", &AnimGltf::add_file)
      .function("clipCount", &AnimGltf::clip_count)
      .function("clipName", &AnimGltf::clip_name)
      .function("clipJson", &AnimGltf::clip_json)
      .function("nodeCount", &AnimGltf::node_count)
      .function("warnings", &AnimGltf::warnings);
  emscripten::function("quatFromEuler", &quat_from_euler_xyzw);
  emscripten::function("ease", &ease_value);
  emscripten::function("cssSteps", &css_steps);
}

}  // namespace kinema::web
