// Reading pbgi_group and pbgi_dependencies from glTF extras (see scenes/group_extras.h).
#include "scenes/group_extras.h"

#include <algorithm>
#include <cmath>

#include <tiny_gltf.h>

#include "core/error.h"

namespace pbgi::scenes {
namespace {

class GroupReader {
 public:
  GroupReader(const tinygltf::Model& model, const std::string& file) : model_(model), file_(file) {}

  GroupAsset run(const std::vector<int>& parents) {
    GroupAsset out;
    std::vector<int> own(model_.nodes.size(), -1);  // the node's own pbgi_group, or -1
    for (std::size_t i = 0; i < model_.nodes.size(); ++i) {
      const tinygltf::Value& extras = model_.nodes[i].extras;
      if (!extras.IsObject() || !extras.Has("pbgi_group")) continue;
      const tinygltf::Value& name = extras.Get("pbgi_group");
      const std::string where = "nodes[" + std::to_string(i) + "].extras.pbgi_group";
      if (!name.IsString() || name.Get<std::string>().empty()) fail(where, "must be a non-empty string");
      own[i] = static_cast<int>(index_of(out.names, name.Get<std::string>(), true));
    }
    out.node_group.assign(model_.nodes.size(), 0);
    for (std::size_t i = 0; i < model_.nodes.size(); ++i) {
      // The nearest ancestor (or the node itself) that names a group; the forest has no cycles.
      int n = static_cast<int>(i);
      while (n >= 0 && own[n] < 0) n = parents[n];
      out.node_group[i] = n >= 0 ? static_cast<std::uint32_t>(own[n]) : 0;
    }
    for (std::size_t s = 0; s < model_.scenes.size(); ++s)
      out.scene_weights.push_back(read_dependencies(model_.scenes[s].extras, "scenes[" + std::to_string(s) + "]", out.names));
    return out;
  }

 private:
  [[noreturn]] void fail(const std::string& where, const std::string& why) const {
    throw InputError(file_ + ": " + where + ": " + why);
  }

  // The group's index; a new name is added when `add`, otherwise it is an error.
  std::uint32_t index_of(std::vector<std::string>& names, const std::string& name, bool add,
                         const std::string& where = "") const {
    auto it = std::find(names.begin(), names.end(), name);
    if (it != names.end()) return static_cast<std::uint32_t>(it - names.begin());
    if (!add) {
      std::string known;
      for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
      fail(where, "no group named '" + name + "' (the file's groups: " + known + ")");
    }
    names.push_back(name);
    return static_cast<std::uint32_t>(names.size() - 1);
  }

  std::vector<DependencyTrack> read_dependencies(const tinygltf::Value& extras, const std::string& scene,
                                                 std::vector<std::string>& names) const {
    std::vector<DependencyTrack> tracks;
    if (!extras.IsObject() || !extras.Has("pbgi_dependencies")) return tracks;
    const std::string where = scene + ".extras.pbgi_dependencies";
    const tinygltf::Value& table = extras.Get("pbgi_dependencies");
    if (!table.IsObject()) fail(where, "must be an object {receiver group: {emitter group: weight}}");
    for (const std::string& receiver : table.Keys()) {
      const std::string row_where = where + "." + receiver;
      const std::uint32_t r = index_of(names, receiver, false, row_where);
      const tinygltf::Value& row = table.Get(receiver);
      if (!row.IsObject()) fail(row_where, "must be an object {emitter group: weight}");
      for (const std::string& emitter : row.Keys()) {
        const std::string entry_where = row_where + "." + emitter;
        DependencyTrack track = read_weight(row.Get(emitter), entry_where);
        track.receiver = r;
        track.emitter = index_of(names, emitter, false, entry_where);
        tracks.push_back(std::move(track));
      }
    }
    return tracks;
  }

  float weight_value(const tinygltf::Value& v, const std::string& where) const {
    if (!v.IsNumber()) fail(where, "a weight must be a number from 0 to 1");
    const double w = v.GetNumberAsDouble();
    if (!(w >= 0.0 && w <= 1.0)) fail(where, "weight " + std::to_string(w) + " is outside [0, 1]");
    return static_cast<float>(w);
  }

  DependencyTrack read_weight(const tinygltf::Value& v, const std::string& where) const {
    DependencyTrack track;
    if (v.IsNumber()) {
      track.times = {0.0f};
      track.values = {weight_value(v, where)};
      return track;
    }
    const char* shape = "must be a number or a track {\"times\": [...], \"values\": [...]}";
    if (!v.IsObject() || !v.Has("times") || !v.Has("values")) fail(where, shape);
    const tinygltf::Value& times = v.Get("times");
    const tinygltf::Value& values = v.Get("values");
    if (!times.IsArray() || !values.IsArray() || times.ArrayLen() == 0) fail(where, shape);
    if (times.ArrayLen() != values.ArrayLen())
      fail(where, "the track has " + std::to_string(times.ArrayLen()) + " times but " +
                      std::to_string(values.ArrayLen()) + " values");
    for (int k = 0; k < static_cast<int>(times.ArrayLen()); ++k) {
      const std::string key_where = where + ".times[" + std::to_string(k) + "]";
      if (!times.Get(k).IsNumber() || !std::isfinite(times.Get(k).GetNumberAsDouble()))
        fail(key_where, "must be a finite number of seconds");
      const float t = static_cast<float>(times.Get(k).GetNumberAsDouble());
      if (!track.times.empty() && !(t > track.times.back())) fail(key_where, "times must be strictly increasing");
      track.times.push_back(t);
      track.values.push_back(weight_value(values.Get(k), where + ".values[" + std::to_string(k) + "]"));
    }
    return track;
  }

  const tinygltf::Model& model_;
  const std::string& file_;
};

}  // namespace

float DependencyTrack::at(float time) const {
  if (!(time > times.front())) return values.front();
  if (!(time < times.back())) return values.back();
  const std::size_t k = static_cast<std::size_t>(std::upper_bound(times.begin(), times.end(), time) - times.begin());
  const float u = (time - times[k - 1]) / (times[k] - times[k - 1]);
  return values[k - 1] + u * (values[k] - values[k - 1]);
}

GroupAsset read_groups(const tinygltf::Model& model, const std::vector<int>& parents, const std::string& file) {
  return GroupReader(model, file).run(parents);
}

std::vector<float> dependency_weights(const std::vector<DependencyTrack>& tracks, std::size_t groups, float time) {
  if (tracks.empty()) return {};
  std::vector<float> weights(groups * groups, 1.0f);
  for (const DependencyTrack& t : tracks) weights[t.receiver * groups + t.emitter] = std::clamp(t.at(time), 0.0f, 1.0f);
  return weights;
}

}  // namespace pbgi::scenes
