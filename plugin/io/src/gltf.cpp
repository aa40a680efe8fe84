// glTF 2.0 reader (skins, meshes, animations) on the position-tracking JSON of toonamp::io.

#include "toonamp/io/gltf.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <glm/gtc/type_ptr.hpp>
#include <glm/gtx/matrix_decompose.hpp>
#include <limits>

#include "json_read.h"
#include "toonamp/io/base64.h"
#include "toonamp/io/file.h"

namespace toonamp::io {

using namespace detail;

namespace {

constexpr std::uint32_t kMagic = 0x46546C67;      // "glTF"
constexpr std::uint32_t kChunkJson = 0x4E4F534A;  // "JSON"
constexpr std::uint32_t kChunkBin = 0x004E4942;   // "BIN\0"
constexpr std::int64_t kMaxIndex = std::numeric_limits<std::int32_t>::max();
constexpr double kMaxClipSeconds = 3600.0;          // key times beyond an hour are refused
constexpr double kMaxKeyValue = 1e30;               // as node numbers: animated translation, scale, weights
constexpr std::int64_t kMaxClipSamples = 1 << 24;  // frames × joints of a resampled clip (~450 MB)

std::uint32_t read_u32(std::string_view b, size_t at) {
  std::uint32_t v;
  std::memcpy(&v, b.data() + at, 4);
  return v;  // glTF is little-endian, as is every platform we build for
}

[[noreturn]] void fail_byte(const std::string& file, size_t byte, const std::string& message) {
  throw ParseError(file, 0, 0, "byte " + std::to_string(byte) + ": " + message);
}

// Takes a quaternion as the file gives it; writes it at unit length to `out` and returns true, or
// returns false when it is zero or not finite. Scaled by its largest component first, so a huge
// one (1e30: its length overflows a float) is a rotation too, not a zero after normalising.
bool unit_rotation(const glm::quat& q, glm::quat& out) {
  const float largest = std::max({std::fabs(q.x), std::fabs(q.y), std::fabs(q.z), std::fabs(q.w)});
  if (!(largest > 0.f) || !std::isfinite(largest)) return false;
  const glm::quat s(q.w / largest, q.x / largest, q.y / largest, q.z / largest);
  const float length = glm::length(s);
  if (!(length > 1e-6f)) return false;
  out = glm::quat(s.w / length, s.x / length, s.y / length, s.z / length);
  return true;
}

std::string percent_decode(std::string_view s) {
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size() && std::isxdigit(static_cast<unsigned char>(s[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(s[i + 2]))) {
      out.push_back(static_cast<char>(std::stoi(std::string(s.substr(i + 1, 2)), nullptr, 16)));
      i += 2;
    } else {
      out.push_back(s[i]);
    }
  }
  return out;
}

struct View {
  int buffer = 0;
  size_t offset = 0, length = 0, stride = 0;
};

struct Accessor {
  const Json* json = nullptr;
  int view = -1;
  size_t offset = 0, count = 0;
  int component = 0;  // componentType
  int components = 1;  // per element
  bool normalized = false;
};

class Reader {
 public:
  Reader(const std::string& file, const std::string& base_dir, const GltfOptions& options)
      : file_(file), base_dir_(base_dir), options_(options) {}

  Gltf run(std::string_view bytes) {
    std::string_view json_text = bytes;
    if (bytes.size() >= 4 && read_u32(bytes, 0) == kMagic) {
      json_text = split_glb(bytes);
    } else if (!bytes.empty() && (static_cast<unsigned char>(bytes[0]) < 9 || bytes.substr(0, 4) == "\x89PNG")) {
      fail_byte(file_, 0, "this is not glTF: neither JSON nor a .glb (no 'glTF' magic)");
    }
    root_ = parse_json(json_text, file_);
    if (root_.kind != Json::Kind::object) fail_at(file_, root_, "a glTF file must be a JSON object");
    check_names_and_extensions(root_);
    read_asset();
    read_buffers();
    read_views();
    read_accessors();
    check_materials();
    read_nodes();
    read_skins();
    read_meshes();
    read_animations();
    return std::move(out_);
  }

 private:
  // ---- helpers
  const Json* member(const Json& o, std::string_view key) { return o.find(key); }
  const std::vector<Json>& array_of(const Json& o, std::string_view key, std::string_view what) {
    static const std::vector<Json> empty;
    const Json* v = o.find(key);
    if (!v) return empty;
    return read_array(file_, *v, what, 0, kMaxIndex);
  }
  int index(const Json& v, std::string_view what, size_t size) {
    if (v.kind != Json::Kind::number || v.number != std::floor(v.number) || v.number < 0)
      fail_at(file_, v, std::string(what) + " must be an index (a whole number >= 0)");
    if (v.number >= static_cast<double>(size))
      fail_at(file_, v, std::string(what) + " is " + number_text(v.number) + ", but there are only " +
                            std::to_string(size));
    return static_cast<int>(v.number);
  }
  int optional_index(const Json& o, std::string_view key, std::string_view what, size_t size) {
    const Json* v = o.find(key);
    return v ? index(*v, what, size) : -1;
  }
  size_t count(const Json& o, std::string_view key, std::string_view what, size_t lo, bool required) {
    const Json* v = o.find(key);
    if (!v) {
      if (required) fail_at(file_, o, std::string(what) + " is missing '" + std::string(key) + "'");
      return 0;
    }
    return static_cast<size_t>(read_integer(file_, *v, what, static_cast<std::int64_t>(lo), std::int64_t{1} << 40));
  }
  const Json& object_at(const Json& v, std::string_view what) {
    if (v.kind != Json::Kind::object)
      fail_at(file_, v, std::string(what) + " must be an object, not " + Json::kind_name(v.kind));
    return v;
  }
  std::size_t size_of(std::string_view key) { return array_of(root_, key, key).size(); }

  // ---- .glb
  std::string_view split_glb(std::string_view b) {
    if (b.size() < 20) fail_byte(file_, b.size(), "a .glb needs a 12-byte header and a JSON chunk");
    if (read_u32(b, 4) != 2)
      fail_byte(file_, 4, "glTF binary version " + std::to_string(read_u32(b, 4)) + "; only 2 is read");
    const std::uint32_t length = read_u32(b, 8);
    if (length > b.size())
      fail_byte(file_, 8, "the header says " + std::to_string(length) + " bytes but the file has " +
                              std::to_string(b.size()));
    b = b.substr(0, length);
    std::string_view json;
    size_t at = 12;
    for (int chunk = 0; at + 8 <= b.size(); ++chunk) {
      const std::uint32_t size = read_u32(b, at), type = read_u32(b, at + 4);
      if (size > b.size() - at - 8)
        fail_byte(file_, at, "chunk " + std::to_string(chunk) + " says " + std::to_string(size) +
                                 " bytes, past the end of the file");
      const std::string_view data = b.substr(at + 8, size);
      if (chunk == 0) {
        if (type != kChunkJson) fail_byte(file_, at + 4, "the first chunk of a .glb must be JSON");
        json = data;
      } else if (chunk == 1 && type == kChunkBin) {
        bin_ = std::string(data);
        has_bin_ = true;
      }
      at += 8 + ((size + 3u) & ~3u);
    }
    if (json.empty()) fail_byte(file_, 12, "the .glb has no JSON chunk");
    return json;
  }

  // ---- generic schema rules: every "name" is a string, every extension is an object
  void check_names_and_extensions(const Json& v) {
    if (v.kind == Json::Kind::array) {
      for (const Json& item : v.items) check_names_and_extensions(item);
      return;
    }
    if (v.kind != Json::Kind::object) return;
    for (const auto& [key, value] : v.members) {
      if (key == "extras") continue;
      if (key == "name" && value.kind != Json::Kind::string)
        fail_at(file_, value, std::string("'name' must be a string, not ") + Json::kind_name(value.kind));
      if (key == "extensions") {
        object_at(value, "'extensions'");
        for (const auto& [ext, body] : value.members)
          if (body.kind != Json::Kind::object)
            fail_at(file_, body, "extension '" + ext + "' must be an object, not " +
                                     Json::kind_name(body.kind));
      }
      check_names_and_extensions(value);
    }
  }

  void read_asset() {
    const Json* asset = member(root_, "asset");
    if (!asset) fail_at(file_, root_, "the file has no 'asset' (is it glTF 2.0?)");
    object_at(*asset, "'asset'");
    const Json* version = asset->find("version");
    if (!version) fail_at(file_, *asset, "'asset' has no 'version'");
    const std::string& v = read_string(file_, *version, "asset.version");
    if (v.rfind("2", 0) != 0) fail_at(file_, *version, "glTF version '" + v + "'; only 2.x is read");
    if (const Json* scene = member(root_, "scene")) index(*scene, "'scene'", size_of("scenes"));
    for (const Json& s : array_of(root_, "scenes", "'scenes'")) {
      object_at(s, "a scene");
      for (const Json& n : array_of(s, "nodes", "scene.nodes")) index(n, "a scene node", size_of("nodes"));
    }
  }

  void read_buffers() {
    const std::vector<Json>& buffers = array_of(root_, "buffers", "'buffers'");
    for (size_t i = 0; i < buffers.size(); ++i) {
      const Json& b = object_at(buffers[i], "a buffer");
      const size_t length = count(b, "byteLength", "buffer.byteLength", 1, true);
      std::string data;
      const Json* uri = b.find("uri");
      if (!uri) {
        if (i != 0 || !has_bin_) fail_at(file_, b, "buffer " + std::to_string(i) + " has no 'uri' and no .glb BIN chunk");
        data = bin_;
      } else {
        const std::string& u = read_string(file_, *uri, "buffer.uri");
        if (u.rfind("data:", 0) == 0) {
          const size_t comma = u.find(',');
          if (comma == std::string::npos || u.substr(0, comma).find(";base64") == std::string::npos)
            fail_at(file_, *uri, "a data: URI must be base64 ('data:...;base64,...')");
          if (Status st = decode_base64(std::string_view(u).substr(comma + 1), data); !st)
            fail_at(file_, *uri, "the base64 data of buffer " + std::to_string(i) + " is not valid base64 (" + st.message() + ")");
        } else {
          const std::string path = (std::filesystem::path(base_dir_) / percent_decode(u)).string();
          if (Status st = read_file(path, options_.max_bytes, data); !st) {
            // The reason alone: the message names the buffer's URI already.
            const std::string& m = st.message();
            const std::string reason = m.rfind(path + ": ", 0) == 0 ? m.substr(path.size() + 2) : m;
            fail_at(file_, *uri, "buffer " + std::to_string(i) + " '" + u + "' cannot be read: " + reason);
          }
        }
      }
      if (data.size() < length)
        fail_at(file_, b, "buffer " + std::to_string(i) + " has " + std::to_string(data.size()) +
                              " bytes but byteLength says " + std::to_string(length));
      buffers_.push_back(std::move(data));
    }
  }

  void read_views() {
    const std::vector<Json>& views = array_of(root_, "bufferViews", "'bufferViews'");
    for (const Json& vj : views) {
      object_at(vj, "a bufferView");
      View v;
      const Json* b = vj.find("buffer");
      if (!b) fail_at(file_, vj, "a bufferView has no 'buffer'");
      v.buffer = index(*b, "bufferView.buffer", buffers_.size());
      v.offset = count(vj, "byteOffset", "bufferView.byteOffset", 0, false);
      v.length = count(vj, "byteLength", "bufferView.byteLength", 1, true);
      v.stride = count(vj, "byteStride", "bufferView.byteStride", 4, false);
      if (v.stride > 252) fail_at(file_, *vj.find("byteStride"), "byteStride must be at most 252");
      if (v.offset + v.length > buffers_[v.buffer].size())
        fail_at(file_, vj, "bufferView bytes " + std::to_string(v.offset) + ".." +
                               std::to_string(v.offset + v.length) + " run past the end of buffer " +
                               std::to_string(v.buffer) + " (" + std::to_string(buffers_[v.buffer].size()) + " bytes)");
      views_.push_back(v);
    }
  }

  static int component_size(int type) {
    switch (type) {
      case 5120: case 5121: return 1;
      case 5122: case 5123: return 2;
      case 5125: case 5126: return 4;
      default: return 0;
    }
  }

  void read_accessors() {
    const std::vector<Json>& accessors = array_of(root_, "accessors", "'accessors'");
    for (const Json& aj : accessors) {
      object_at(aj, "an accessor");
      Accessor a;
      a.json = &aj;
      a.view = optional_index(aj, "bufferView", "accessor.bufferView", views_.size());
      a.offset = count(aj, "byteOffset", "accessor.byteOffset", 0, false);
      a.count = count(aj, "count", "accessor.count", 1, true);
      const Json* ct = aj.find("componentType");
      if (!ct) fail_at(file_, aj, "an accessor has no 'componentType'");
      a.component = static_cast<int>(read_integer(file_, *ct, "accessor.componentType", 5120, 5126));
      if (component_size(a.component) == 0 || a.component == 5124)
        fail_at(file_, *ct, "componentType " + std::to_string(a.component) + " is not a glTF component type");
      if (const Json* n = aj.find("normalized")) a.normalized = read_bool(file_, *n, "accessor.normalized");
      const Json* tj = aj.find("type");
      if (!tj) fail_at(file_, aj, "an accessor has no 'type'");
      const std::string& t = read_string(file_, *tj, "accessor.type");
      static const std::pair<const char*, int> types[] = {{"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4},
                                                          {"MAT2", 4},   {"MAT3", 9}, {"MAT4", 16}};
      a.components = 0;
      for (const auto& [name, n] : types)
        if (t == name) a.components = n;
      if (a.components == 0) fail_at(file_, *tj, "accessor type '" + t + "' is not a glTF type");
      if (a.view >= 0) {
        const View& v = views_[a.view];
        const size_t element = static_cast<size_t>(a.components) * component_size(a.component);
        const size_t stride = v.stride ? v.stride : element;
        if (a.count > (std::size_t{1} << 32) ||
            a.offset + stride * (a.count - 1) + element > v.length)
          fail_at(file_, aj, "accessor of " + std::to_string(a.count) + " " + t +
                                 " elements runs past the end of its bufferView (" +
                                 std::to_string(v.length) + " bytes)");
      }
      accessors_.push_back(a);
    }
  }

  // Reads an accessor as floats (normalised integers scaled to [0,1] / [-1,1]).
  std::vector<float> floats(int index_, int want_components, std::string_view what) {
    const Accessor& a = accessors_[index_];
    if (a.components != want_components)
      fail_at(file_, *a.json, std::string(what) + " needs " + std::to_string(want_components) +
                                  " components per element, this accessor has " + std::to_string(a.components));
    if (a.json->find("sparse")) fail_at(file_, *a.json->find("sparse"), "sparse accessors are not supported");
    std::vector<float> out(a.count * a.components, 0.f);
    if (a.view < 0) return out;
    const View& v = views_[a.view];
    const int cs = component_size(a.component);
    const size_t stride = v.stride ? v.stride : static_cast<size_t>(a.components) * cs;
    const char* base = buffers_[v.buffer].data() + v.offset + a.offset;
    for (size_t i = 0; i < a.count; ++i)
      for (int c = 0; c < a.components; ++c) {
        const char* p = base + i * stride + static_cast<size_t>(c) * cs;
        float f = 0.f;
        switch (a.component) {
          case 5126: std::memcpy(&f, p, 4); break;
          case 5121: f = static_cast<unsigned char>(*p) / (a.normalized ? 255.f : 1.f); break;
          case 5120: f = std::max(static_cast<signed char>(*p) / (a.normalized ? 127.f : 1.f), a.normalized ? -1.f : -1e9f); break;
          case 5123: { std::uint16_t u; std::memcpy(&u, p, 2); f = u / (a.normalized ? 65535.f : 1.f); break; }
          case 5122: { std::int16_t s; std::memcpy(&s, p, 2); f = std::max(s / (a.normalized ? 32767.f : 1.f), a.normalized ? -1.f : -1e9f); break; }
          case 5125: { std::uint32_t u; std::memcpy(&u, p, 4); f = static_cast<float>(u); break; }
        }
        if (!std::isfinite(f)) fail_at(file_, *a.json, std::string(what) + " holds a value that is not finite");
        out[i * a.components + c] = f;
      }
    return out;
  }

  std::vector<std::uint32_t> integers(int index_, std::string_view what) {
    const Accessor& a = accessors_[index_];
    if (a.component == 5126 || a.component == 5120 || a.component == 5122)
      fail_at(file_, *a.json, std::string(what) + " must use unsigned integer components");
    if (a.json->find("sparse")) fail_at(file_, *a.json->find("sparse"), "sparse accessors are not supported");
    std::vector<std::uint32_t> out(a.count * a.components, 0);
    if (a.view < 0) return out;
    const View& v = views_[a.view];
    const int cs = component_size(a.component);
    const size_t stride = v.stride ? v.stride : static_cast<size_t>(a.components) * cs;
    const char* base = buffers_[v.buffer].data() + v.offset + a.offset;
    for (size_t i = 0; i < a.count; ++i)
      for (int c = 0; c < a.components; ++c) {
        const char* p = base + i * stride + static_cast<size_t>(c) * cs;
        std::uint32_t u = 0;
        if (cs == 1) u = static_cast<unsigned char>(*p);
        else if (cs == 2) { std::uint16_t s; std::memcpy(&s, p, 2); u = s; }
        else std::memcpy(&u, p, 4);
        out[i * a.components + c] = u;
      }
    return out;
  }

  void check_texture_info(const Json& t, std::string_view what) {
    object_at(t, what);
    if (const Json* c = t.find("texCoord")) read_integer(file_, *c, "texCoord", 0, 64);
    if (const Json* s = t.find("scale")) read_number(file_, *s, std::string(what) + ".scale", -1e30, 1e30);
    if (const Json* s = t.find("strength")) read_number(file_, *s, std::string(what) + ".strength", -1e30, 1e30);
    const Json* i = t.find("index");
    if (!i) fail_at(file_, t, std::string(what) + " has no 'index'");
    index(*i, std::string(what) + ".index", size_of("textures"));
  }

  void check_materials() {
    for (const Json& t : array_of(root_, "textures", "'textures'")) {
      object_at(t, "a texture");
      optional_index(t, "source", "texture.source", size_of("images"));
      optional_index(t, "sampler", "texture.sampler", size_of("samplers"));
    }
    for (const Json& m : array_of(root_, "materials", "'materials'")) {
      object_at(m, "a material");
      if (const Json* p = m.find("pbrMetallicRoughness")) {
        object_at(*p, "pbrMetallicRoughness");
        for (const char* key : {"baseColorTexture", "metallicRoughnessTexture"})
          if (const Json* t = p->find(key)) check_texture_info(*t, key);
        if (const Json* f = p->find("baseColorFactor")) read_array(file_, *f, "baseColorFactor", 4, 4);
        for (const char* key : {"metallicFactor", "roughnessFactor"})
          if (const Json* f = p->find(key)) read_number(file_, *f, key, 0.0, 1.0);
      }
      for (const char* key : {"normalTexture", "occlusionTexture", "emissiveTexture"})
        if (const Json* t = m.find(key)) check_texture_info(*t, key);
    }
  }

  // ---- nodes -> skeleton
  void read_nodes() {
    const std::vector<Json>& nodes = array_of(root_, "nodes", "'nodes'");
    const size_t n = nodes.size();
    std::vector<int> parent(n, -1);
    std::vector<std::vector<int>> children(n);
    for (size_t i = 0; i < n; ++i) {
      object_at(nodes[i], "a node");
      for (const Json& c : array_of(nodes[i], "children", "node.children")) {
        const int ci = index(c, "a child node", n);
        if (parent[ci] >= 0 || ci == static_cast<int>(i))
          fail_at(file_, c, "node " + std::to_string(ci) + " has two parents (the node tree must be a forest)");
        parent[ci] = static_cast<int>(i);
        children[i].push_back(ci);
      }
    }
    out_.joint_of_node.assign(n, -1);
    // Depth first from every root: parents before children; a cycle leaves nodes unvisited.
    std::vector<int> stack;
    for (size_t r = n; r-- > 0;)
      if (parent[r] < 0) stack.push_back(static_cast<int>(r));
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      const Json& node = nodes[i];
      Joint j;
      const Json* name = node.find("name");
      j.name = name ? name->string : "node" + std::to_string(i);
      j.parent = parent[i] >= 0 ? out_.joint_of_node[parent[i]] : -1;
      read_transform(node, j);
      out_.joint_of_node[i] = out_.skeleton.size();
      out_.skeleton.joints.push_back(j);
      for (size_t c = children[i].size(); c-- > 0;) stack.push_back(children[i][c]);
    }
    for (size_t i = 0; i < n; ++i)
      if (out_.joint_of_node[i] < 0) fail_at(file_, nodes[i], "node " + std::to_string(i) + " is part of a cycle of children");
  }

  void read_transform(const Json& node, Joint& j) {
    auto numbers = [&](const Json& v, std::string_view what, size_t k, float* out) {
      const std::vector<Json>& a = read_array(file_, v, what, k, k);
      for (size_t i = 0; i < k; ++i) out[i] = static_cast<float>(read_number(file_, a[i], what, -1e30, 1e30));
    };
    if (const Json* m = node.find("matrix")) {
      float f[16];
      numbers(*m, "node.matrix", 16, f);
      const glm::mat4 mat = glm::make_mat4(f);
      glm::vec3 skew;
      glm::vec4 perspective;
      glm::quat r;
      glm::decompose(mat, j.rest_scale, r, j.rest_offset, skew, perspective);
      j.rest_rotation = glm::normalize(r);
    }
    if (const Json* t = node.find("translation")) numbers(*t, "node.translation", 3, &j.rest_offset.x);
    if (const Json* s = node.find("scale")) numbers(*s, "node.scale", 3, &j.rest_scale.x);
    if (const Json* r = node.find("rotation")) {
      float q[4];
      numbers(*r, "node.rotation", 4, q);
      const glm::quat rq(q[3], q[0], q[1], q[2]);
      if (!unit_rotation(rq, j.rest_rotation)) fail_at(file_, *r, "node.rotation is not a rotation (zero quaternion)");
    }
  }

  void read_skins() {
    const std::vector<Json>& skins = array_of(root_, "skins", "'skins'");
    for (const Json& sj : skins) {
      object_at(sj, "a skin");
      GltfSkin skin;
      if (const Json* name = sj.find("name")) skin.name = name->string;
      const Json* joints = sj.find("joints");
      if (!joints) fail_at(file_, sj, "a skin has no 'joints'");
      for (const Json& j : read_array(file_, *joints, "skin.joints", 1, 1 << 16))
        skin.binding.joints.push_back(out_.joint_of_node[index(j, "a skin joint", out_.joint_of_node.size())]);
      const size_t n = skin.binding.joints.size();
      skin.binding.inverse_bind.assign(n, glm::mat4(1.f));
      if (const Json* ib = sj.find("inverseBindMatrices")) {
        const int a = index(*ib, "skin.inverseBindMatrices", accessors_.size());
        const std::vector<float> m = floats(a, 16, "inverseBindMatrices");
        if (m.size() / 16 < n)
          fail_at(file_, *ib, "inverseBindMatrices has " + std::to_string(m.size() / 16) +
                                  " matrices for " + std::to_string(n) + " joints");
        for (size_t i = 0; i < n; ++i) skin.binding.inverse_bind[i] = glm::make_mat4(&m[i * 16]);
      }
      optional_index(sj, "skeleton", "skin.skeleton", out_.joint_of_node.size());
      out_.skins.push_back(std::move(skin));
    }
  }

  void read_meshes() {
    const std::vector<Json>& meshes = array_of(root_, "meshes", "'meshes'");
    // Validate every mesh, used or not (index ranges are checked for every primitive).
    std::vector<std::vector<GltfMesh>> built(meshes.size());
    for (size_t m = 0; m < meshes.size(); ++m) {
      const Json& mj = object_at(meshes[m], "a mesh");
      const Json* prims = mj.find("primitives");
      if (!prims) fail_at(file_, mj, "mesh " + std::to_string(m) + " has no 'primitives'");
      for (const Json& pj : read_array(file_, *prims, "mesh.primitives", 1, 1 << 16)) {
        object_at(pj, "a mesh primitive");
        const Json* attrs = pj.find("attributes");
        if (!attrs) fail_at(file_, pj, "a primitive has no 'attributes'");
        object_at(*attrs, "primitive.attributes");
        for (const auto& [key, value] : attrs->members) index(value, "attribute " + key, accessors_.size());
        const int mode = pj.find("mode") ? static_cast<int>(read_integer(file_, *pj.find("mode"), "primitive.mode", 0, 6)) : 4;
        const Json* pos = attrs->find("POSITION");
        if (!pos) continue;  // nothing to place
        GltfMesh gm;
        if (const Json* name = mj.find("name")) gm.name = name->string;
        const std::vector<float> p = floats(index(*pos, "POSITION", accessors_.size()), 3, "POSITION");
        const size_t vertices = p.size() / 3;
        for (size_t v = 0; v < vertices; ++v) gm.mesh.positions.emplace_back(p[3 * v], p[3 * v + 1], p[3 * v + 2]);
        if (const Json* nj = attrs->find("NORMAL")) {
          const std::vector<float> nrm = floats(index(*nj, "NORMAL", accessors_.size()), 3, "NORMAL");
          if (nrm.size() != p.size()) fail_at(file_, *nj, "NORMAL and POSITION have different counts");
          for (size_t v = 0; v < vertices; ++v) gm.mesh.normals.emplace_back(nrm[3 * v], nrm[3 * v + 1], nrm[3 * v + 2]);
        }
        const Json* jj = attrs->find("JOINTS_0");
        const Json* wj = attrs->find("WEIGHTS_0");
        if ((jj == nullptr) != (wj == nullptr))
          fail_at(file_, *attrs, "JOINTS_0 and WEIGHTS_0 must come together");
        if (jj) {
          const std::vector<std::uint32_t> js = integers(index(*jj, "JOINTS_0", accessors_.size()), "JOINTS_0");
          const std::vector<float> ws = floats(index(*wj, "WEIGHTS_0", accessors_.size()), 4, "WEIGHTS_0");
          if (js.size() != vertices * 4) fail_at(file_, *jj, "JOINTS_0 must be VEC4 with one element per vertex");
          if (ws.size() != vertices * 4) fail_at(file_, *wj, "WEIGHTS_0 must have one element per vertex");
          for (size_t v = 0; v < vertices; ++v) {
            std::array<std::uint16_t, 4> k{};
            for (int c = 0; c < 4; ++c) {
              if (js[4 * v + c] > 0xFFFF) fail_at(file_, *jj, "a joint index is larger than 65535");
              k[c] = static_cast<std::uint16_t>(js[4 * v + c]);
            }
            gm.mesh.joints.push_back(k);
            gm.mesh.weights.emplace_back(ws[4 * v], ws[4 * v + 1], ws[4 * v + 2], ws[4 * v + 3]);
          }
          normalise_weights(gm.mesh);
        }
        if (const Json* tj = pj.find("targets")) {
          // Morph targets: per-vertex offsets of the positions (and normals) of this primitive.
          for (const Json& t : read_array(file_, *tj, "primitive.targets", 0, 1 << 10)) {
            object_at(t, "a morph target");
            MorphTarget target;
            for (const auto& [key, value] : t.members) index(value, "morph target " + key, accessors_.size());
            if (const Json* tp = t.find("POSITION")) {
              const std::vector<float> d = floats(index(*tp, "morph target POSITION", accessors_.size()), 3, "morph target POSITION");
              if (d.size() != p.size()) fail_at(file_, *tp, "a morph target's POSITION must have one element per vertex");
              for (size_t v = 0; v < vertices; ++v) target.positions.emplace_back(d[3 * v], d[3 * v + 1], d[3 * v + 2]);
            }
            if (const Json* tn = t.find("NORMAL"); tn && !gm.mesh.normals.empty()) {
              const std::vector<float> d = floats(index(*tn, "morph target NORMAL", accessors_.size()), 3, "morph target NORMAL");
              if (d.size() != p.size()) fail_at(file_, *tn, "a morph target's NORMAL must have one element per vertex");
              for (size_t v = 0; v < vertices; ++v) target.normals.emplace_back(d[3 * v], d[3 * v + 1], d[3 * v + 2]);
            }
            gm.mesh.targets.push_back(std::move(target));
          }
          gm.mesh.target_weights.assign(gm.mesh.targets.size(), 0.f);
          if (const Json* wj2 = mj.find("weights")) {
            const std::vector<Json>& ws = read_array(file_, *wj2, "mesh.weights", gm.mesh.targets.size(), gm.mesh.targets.size());
            for (size_t t = 0; t < ws.size(); ++t)
              gm.mesh.target_weights[t] = static_cast<float>(read_number(file_, ws[t], "mesh.weights", -1e6, 1e6));
          }
        }
        if (const Json* ij = pj.find("indices")) {
          const std::vector<std::uint32_t> idx = integers(index(*ij, "primitive.indices", accessors_.size()), "indices");
          for (size_t i = 0; i < idx.size(); ++i)
            if (idx[i] >= vertices)
              fail_at(file_, *ij, "index " + std::to_string(i) + " of the primitive is " + std::to_string(idx[i]) +
                                      ", past its " + std::to_string(vertices) + " vertices");
          if (mode == 4) gm.mesh.indices = idx;
        } else if (mode == 4) {
          for (size_t v = 0; v < vertices; ++v) gm.mesh.indices.push_back(static_cast<std::uint32_t>(v));
        }
        if (mode != 4) continue;  // only triangle lists are kept
        if (gm.mesh.indices.size() % 3 != 0) fail_at(file_, pj, "a triangle primitive's index count is not a multiple of 3");
        built[m].push_back(std::move(gm));
      }
    }
    // Place meshes at their nodes; a skinned node's joints must fit its skin's palette.
    const std::vector<Json>& nodes = array_of(root_, "nodes", "'nodes'");
    for (size_t i = 0; i < nodes.size(); ++i) {
      const int mesh = optional_index(nodes[i], "mesh", "node.mesh", meshes.size());
      const int skin = optional_index(nodes[i], "skin", "node.skin", out_.skins.size());
      if (mesh < 0) continue;
      for (GltfMesh gm : built[mesh]) {
        gm.joint = out_.joint_of_node[i];
        if (skin >= 0 && !gm.mesh.joints.empty()) {
          gm.skin = skin;
          const size_t palette = out_.skins[skin].binding.joints.size();
          for (const auto& k : gm.mesh.joints)
            for (int c = 0; c < 4; ++c)
              if (k[c] >= palette)
                fail_at(file_, nodes[i], "mesh '" + gm.name + "' uses joint " + std::to_string(k[c]) +
                                             " but its skin has " + std::to_string(palette));
        } else {
          gm.mesh.joints.clear();
          gm.mesh.weights.clear();
        }
        out_.meshes.push_back(std::move(gm));
      }
    }
  }

  // ---- animations -> clips
  enum Path { kTranslation, kRotation, kScale, kWeights };
  struct Channel {
    int joint;
    Path path;
    int components;     // 3, 4 (rotation) or the mesh's morph target count (weights)
    int interpolation;  // 0 linear, 1 step, 2 cubic
    std::vector<float> times, values;
  };

  // Writes key k's value (part 0 in-tangent, 1 value, 2 out-tangent for cubic) times `scale`
  // added into out (or assigned when `add` is false).
  static void key_value(const Channel& c, size_t k, int part, float scale, bool add, float* out) {
    const size_t n = static_cast<size_t>(c.components);
    const size_t stride = c.interpolation == 2 ? 3 : 1;
    const float* v = &c.values[(k * stride + static_cast<size_t>(part)) * n];
    for (size_t i = 0; i < n; ++i) out[i] = (add ? out[i] : 0.f) + v[i] * scale;
  }

  // The channel's value at time t into out (components floats; rotations as x, y, z, w).
  static void evaluate(const Channel& c, double t, float* out) {
    const size_t n = c.times.size();
    const int middle = c.interpolation == 2 ? 1 : 0;
    if (t <= c.times.front() || n == 1) return key_value(c, 0, middle, 1.f, false, out);
    if (t >= c.times.back()) return key_value(c, n - 1, middle, 1.f, false, out);
    const size_t k = static_cast<size_t>(std::upper_bound(c.times.begin(), c.times.end(), static_cast<float>(t)) - c.times.begin()) - 1;
    const double span = c.times[k + 1] - c.times[k];
    const float s = span > 0.0 ? static_cast<float>((t - c.times[k]) / span) : 0.f;
    if (c.interpolation == 1) return key_value(c, k, 0, 1.f, false, out);
    if (c.interpolation == 2) {
      const float s2 = s * s, s3 = s2 * s, d = static_cast<float>(span);
      key_value(c, k, 1, 2 * s3 - 3 * s2 + 1, false, out);
      key_value(c, k, 2, (s3 - 2 * s2 + s) * d, true, out);
      key_value(c, k + 1, 1, -2 * s3 + 3 * s2, true, out);
      key_value(c, k + 1, 0, (s3 - s2) * d, true, out);
      return;
    }
    if (c.path == kRotation) {
      float a[4], b[4];
      key_value(c, k, 0, 1.f, false, a);
      key_value(c, k + 1, 0, 1.f, false, b);
      const glm::quat qa(a[3], a[0], a[1], a[2]), qb(b[3], b[0], b[1], b[2]);
      const glm::quat q = glm::slerp(qa, glm::dot(qa, qb) < 0.f ? -qb : qb, s);
      out[0] = q.x, out[1] = q.y, out[2] = q.z, out[3] = q.w;
      return;
    }
    key_value(c, k, 0, 1.f - s, false, out);
    key_value(c, k + 1, 0, s, true, out);
  }

  // The number of morph targets of the mesh at a node (0 when it has none).
  size_t morph_targets_at(int node) const {
    const std::vector<Json>& nodes = root_.find("nodes")->items;
    const Json* mesh = nodes[static_cast<size_t>(node)].find("mesh");
    if (!mesh) return 0;
    const Json* meshes = root_.find("meshes");
    const Json& mj = meshes->items[static_cast<size_t>(mesh->number)];
    const Json* prims = mj.find("primitives");
    if (!prims || prims->items.empty()) return 0;
    const Json* targets = prims->items[0].find("targets");
    return targets ? targets->items.size() : 0;
  }

  void read_animations() {
    const std::vector<Json>& animations = array_of(root_, "animations", "'animations'");
    for (size_t ai = 0; ai < animations.size(); ++ai) {
      const Json& aj = object_at(animations[ai], "an animation");
      GltfAnimation anim;
      anim.name = aj.find("name") ? aj.find("name")->string : "animation" + std::to_string(ai);
      const Json* samplers_j = aj.find("samplers");
      const Json* channels_j = aj.find("channels");
      if (!samplers_j || !channels_j) fail_at(file_, aj, "an animation needs 'samplers' and 'channels'");
      const std::vector<Json>& samplers = read_array(file_, *samplers_j, "animation.samplers", 1, 1 << 20);
      const std::vector<Json>& channels = read_array(file_, *channels_j, "animation.channels", 1, 1 << 20);
      anim.channels = static_cast<int>(channels.size());
      std::vector<Channel> kept;
      for (const Json& cj : channels) {
        object_at(cj, "an animation channel");
        const Json* sampler = cj.find("sampler");
        const Json* target = cj.find("target");
        if (!sampler || !target) fail_at(file_, cj, "an animation channel needs 'sampler' and 'target'");
        const Json& sj = object_at(samplers[index(*sampler, "channel.sampler", samplers.size())], "a sampler");
        object_at(*target, "channel.target");
        const Json* path_j = target->find("path");
        if (!path_j) fail_at(file_, *target, "channel.target has no 'path'");
        const std::string& path = read_string(file_, *path_j, "target.path");
        Channel c;
        if (path == "translation") c.path = kTranslation;
        else if (path == "rotation") c.path = kRotation;
        else if (path == "scale") c.path = kScale;
        else if (path == "weights") c.path = kWeights;
        else fail_at(file_, *path_j, "target.path '" + path + "' is not translation, rotation, scale or weights");
        const int node = optional_index(*target, "node", "target.node", out_.joint_of_node.size());
        const Json* in = sj.find("input");
        const Json* outj = sj.find("output");
        if (!in || !outj) fail_at(file_, sj, "a sampler needs 'input' and 'output'");
        std::string interp = "LINEAR";
        if (const Json* ij = sj.find("interpolation")) interp = read_string(file_, *ij, "sampler.interpolation");
        if (interp == "LINEAR") c.interpolation = 0;
        else if (interp == "STEP") c.interpolation = 1;
        else if (interp == "CUBICSPLINE") c.interpolation = 2;
        else fail_at(file_, *sj.find("interpolation"), "interpolation '" + interp + "' is not LINEAR, STEP or CUBICSPLINE");
        c.times = floats(index(*in, "sampler.input", accessors_.size()), 1, "sampler.input (key times)");
        for (size_t k = 0; k < c.times.size(); ++k)
          if (std::fabs(c.times[k]) > kMaxClipSeconds)  // (floats() refused non-finite ones)
            fail_at(file_, *in, "key time " + std::to_string(k) + " is " + number_text(c.times[k]) +
                                    " s; key times must be within " + number_text(kMaxClipSeconds) + " s");
        for (size_t k = 1; k < c.times.size(); ++k)
          if (c.times[k] < c.times[k - 1]) fail_at(file_, *in, "key times must not decrease (key " + std::to_string(k) + ")");
        if (node < 0) {  // a channel for an extension's target: checked, not kept
          index(*outj, "sampler.output", accessors_.size());
          if (!c.times.empty()) anim.duration = std::max(anim.duration, static_cast<double>(c.times.back()));
          continue;
        }
        if (c.path == kWeights) {
          const size_t targets = morph_targets_at(node);
          if (targets == 0) fail_at(file_, *target, "a 'weights' channel targets node " + std::to_string(node) + ", whose mesh has no morph targets");
          c.components = static_cast<int>(targets);
          // Weights are scalars, `targets` of them per key.
          c.values = floats(index(*outj, "sampler.output", accessors_.size()), 1, "sampler.output (morph weights)");
        } else {
          c.components = c.path == kRotation ? 4 : 3;
          c.values = floats(index(*outj, "sampler.output", accessors_.size()), c.components, "sampler.output");
        }
        // Keys as large as a node's own numbers may be (rotations are normalised): a finite key of
        // 1e38 would overflow to infinity in the first sum that used it.
        if (c.path != kRotation)
          for (size_t k = 0; k < c.values.size(); ++k)
            if (std::fabs(c.values[k]) > static_cast<float>(kMaxKeyValue))
              fail_at(file_, *outj, "sampler.output (" + path + ") value " + std::to_string(k) + " is " +
                                        number_text(c.values[k]) + "; animated " + path + " must be within +-" +
                                        number_text(kMaxKeyValue));
        const size_t per_key = c.interpolation == 2 ? 3 : 1;
        if (c.times.empty()) fail_at(file_, *in, "sampler.input has no key times");
        if (c.values.size() != c.times.size() * per_key * static_cast<size_t>(c.components))
          fail_at(file_, *outj, "sampler.output has " + std::to_string(c.values.size() / c.components) + " values for " +
                                    std::to_string(c.times.size()) + " key times");
        c.joint = out_.joint_of_node[node];
        anim.duration = std::max(anim.duration, static_cast<double>(c.times.back()));
        kept.push_back(std::move(c));
      }
      // The clip is resampled at the frame rate: bounded, so a small file cannot ask for gigabytes.
      const double frames = anim.duration * (options_.frame_rate > 0.0 ? options_.frame_rate : 60.0) + 1.0;
      if (frames * double(std::max<size_t>(out_.skeleton.size(), 1)) > double(kMaxClipSamples))
        fail_at(file_, aj, "animation '" + anim.name + "' lasts " + number_text(anim.duration) + " s: " +
                               number_text(std::floor(frames)) + " frames of " + std::to_string(out_.skeleton.size()) +
                               " joints exceed the " + std::to_string(kMaxClipSamples) + " joint samples a clip may hold");
      anim.clip = resample(kept, anim.duration);
      out_.animations.push_back(std::move(anim));
    }
  }

  Clip resample(const std::vector<Channel>& channels, double duration) {
    Clip clip;
    const Skeleton& s = out_.skeleton;
    clip.joint_count = s.size();
    const double rate = options_.frame_rate > 0.0 ? options_.frame_rate : 60.0;
    clip.frame_count = std::max(2, static_cast<int>(std::lround(duration * rate)) + 1);
    clip.frame_time = duration > 0.0 ? duration / (clip.frame_count - 1) : 1.0 / rate;
    clip.rotations.resize(static_cast<size_t>(clip.frame_count) * clip.joint_count);
    clip.translations.resize(clip.rotations.size());
    bool scaled = false;
    for (const Channel& c : channels) {
      scaled = scaled || c.path == kScale;
      if (c.path != kWeights) continue;
      bool seen = false;
      for (const MorphTrack& t : clip.morph_tracks) seen = seen || t.joint == c.joint;
      if (!seen) {
        clip.morph_tracks.push_back({c.joint, clip.weight_count, c.components});
        clip.weight_count += c.components;
      }
    }
    if (scaled) clip.scales.resize(clip.rotations.size());
    clip.weights.assign(static_cast<size_t>(clip.frame_count) * clip.weight_count, 0.f);
    for (int f = 0; f < clip.frame_count; ++f)
      for (int j = 0; j < clip.joint_count; ++j) {
        clip.rotation(f, j) = s.joints[j].rest_rotation;
        clip.translation(f, j) = s.joints[j].rest_offset;
        if (scaled) clip.scales[static_cast<size_t>(f) * clip.joint_count + j] = s.joints[j].rest_scale;
      }
    // Weights a clip does not animate hold the mesh's default weights.
    for (const MorphTrack& t : clip.morph_tracks)
      for (const GltfMesh& m : out_.meshes)
        if (m.joint == t.joint && m.mesh.target_weights.size() == static_cast<size_t>(t.count))
          for (int f = 0; f < clip.frame_count; ++f)
            std::copy(m.mesh.target_weights.begin(), m.mesh.target_weights.end(),
                      clip.weights.begin() + static_cast<std::ptrdiff_t>(f) * clip.weight_count + t.first);
    std::vector<float> v;
    for (const Channel& c : channels) {
      v.resize(static_cast<size_t>(c.components));
      const MorphTrack* track = nullptr;
      for (const MorphTrack& t : clip.morph_tracks)
        if (c.path == kWeights && t.joint == c.joint) track = &t;
      for (int f = 0; f < clip.frame_count; ++f) {
        evaluate(c, f * clip.frame_time, v.data());
        switch (c.path) {
          case kRotation: {
            // A key that is no rotation (zero, or not finite between keys) holds the rest pose.
            if (!unit_rotation(glm::quat(v[3], v[0], v[1], v[2]), clip.rotation(f, c.joint)))
              clip.rotation(f, c.joint) = s.joints[c.joint].rest_rotation;
            break;
          }
          case kTranslation: clip.translation(f, c.joint) = glm::vec3(v[0], v[1], v[2]); break;
          case kScale: clip.scales[static_cast<size_t>(f) * clip.joint_count + c.joint] = glm::vec3(v[0], v[1], v[2]); break;
          case kWeights:
            std::copy(v.begin(), v.end(), clip.weights.begin() + static_cast<std::ptrdiff_t>(f) * clip.weight_count + track->first);
            break;
        }
      }
    }
    return clip;
  }

  const std::string& file_;
  std::string base_dir_;
  GltfOptions options_;
  Json root_;
  std::string bin_;
  bool has_bin_ = false;
  std::vector<std::string> buffers_;
  std::vector<View> views_;
  std::vector<Accessor> accessors_;
  Gltf out_;
};

}  // namespace

Status parse_gltf(std::string_view bytes, const std::string& file_name, const std::string& base_dir, Gltf& out,
                  const GltfOptions& options) {
  return guarded([&] { out = Reader(file_name, base_dir, options).run(bytes); });
}

Status read_gltf(const std::string& path, Gltf& out, const GltfOptions& options) {
  return guarded([&] {
    const std::string bytes = read_whole_file(path, options.max_bytes);
    out = Reader(path, std::filesystem::path(path).parent_path().string(), options).run(bytes);
  });
}

}  // namespace toonamp::io
