// What a glTF file holds for drawing that io::read_gltf leaves out (uvs, base colour, texture),
// read from the same file after io::read_gltf has validated its structure. Walks the placed
// primitives in the order io::read_gltf lists them (nodes in order, each node's mesh's triangle
// primitives in order) and checks every range again before reading: never trusts the file.

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <optional>

#include "toonamp/io/base64.h"
#include "toonamp/io/file.h"
#include "toonamp/io/json.h"
#include "toonamp/render/error.h"
#include "toonamp/render/skinned_model.h"

#if __has_include(<stb/stb_image.h>)
#define TOONAMP_HAVE_STB_IMAGE 1
#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_STATIC
#define STBI_ONLY_PNG
#define STBI_ONLY_JPEG
#define STBI_NO_STDIO
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wpedantic"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wimplicit-fallthrough"
#include <stb/stb_image.h>
#pragma GCC diagnostic pop
#endif

namespace toonamp::render {

namespace {

using io::Json;

std::uint32_t u32(std::string_view b, std::size_t at) {
  std::uint32_t v;
  std::memcpy(&v, b.data() + at, 4);
  return v;
}

double number_of(const Json* j, double fallback) {
  return j && j->kind == Json::Kind::number && std::isfinite(j->number) ? j->number : fallback;
}
int index_of(const Json* j) {
  if (!j || j->kind != Json::Kind::number || j->number < 0 || j->number != std::floor(j->number) || j->number > 1e9)
    return -1;
  return int(j->number);
}
const Json* item(const Json& root, std::string_view array, int i) {
  const Json* a = root.find(array);
  if (!a || a->kind != Json::Kind::array || i < 0 || std::size_t(i) >= a->items.size()) return nullptr;
  return &a->items[std::size_t(i)];
}

class Appearance {
 public:
  Appearance(const std::string& path, std::vector<std::string>* notes) : path_(path), notes_(notes) {
    const std::filesystem::path p(path);
    base_dir_ = p.has_parent_path() ? p.parent_path().string() : ".";
    if (const Status st = io::read_file(path, std::size_t(1) << 30, bytes_); !st) throw Error(st.message());
    std::string_view json = bytes_;
    if (bytes_.size() >= 20 && u32(bytes_, 0) == 0x46546C67) {
      // .glb: header, JSON chunk, optional BIN chunk (io::read_gltf checked the layout).
      const std::uint32_t json_len = u32(bytes_, 12);
      json = std::string_view(bytes_).substr(20, json_len);
      const std::size_t bin_at = 20 + std::size_t(json_len);
      if (bin_at + 8 <= bytes_.size() && u32(bytes_, bin_at + 4) == 0x004E4942)
        bin_ = std::string_view(bytes_).substr(bin_at + 8, std::min<std::size_t>(u32(bytes_, bin_at), bytes_.size() - bin_at - 8));
    }
    if (const Status st = io::parse_json(json, path, root_); !st) throw Error(st.message());
  }

  // The placed triangle primitives, in io::read_gltf's order.
  std::vector<const Json*> placed_primitives() const {
    std::vector<const Json*> out;
    const Json* nodes = root_.find("nodes");
    if (!nodes || nodes->kind != Json::Kind::array) return out;
    for (const Json& node : nodes->items) {
      const Json* mesh = item(root_, "meshes", index_of(node.find("mesh")));
      if (!mesh) continue;
      const Json* prims = mesh->find("primitives");
      if (!prims || prims->kind != Json::Kind::array) continue;
      for (const Json& p : prims->items) {
        const Json* attrs = p.find("attributes");
        if (!attrs || !attrs->find("POSITION")) continue;
        if (int(number_of(p.find("mode"), 4)) != 4) continue;
        out.push_back(&p);
      }
    }
    return out;
  }

  // TEXCOORD_0 of a primitive (float, or normalised unsigned byte / short), empty when absent
  // or unreadable.
  std::vector<glm::vec2> uvs(const Json& primitive, std::size_t vertices) {
    std::vector<glm::vec2> out;
    const Json* attrs = primitive.find("attributes");
    const Json* acc = attrs ? item(root_, "accessors", index_of(attrs->find("TEXCOORD_0"))) : nullptr;
    if (!acc) return out;
    const Json* type = acc->find("type");
    if (!type || type->string != "VEC2" || acc->find("sparse")) return out;
    const int component = int(number_of(acc->find("componentType"), 0));
    const std::size_t size = component == 5126 ? 4 : component == 5123 ? 2 : component == 5121 ? 1 : 0;
    const std::size_t count = std::size_t(number_of(acc->find("count"), 0));
    if (size == 0 || count != vertices) return out;
    const std::optional<std::string_view> view = view_bytes(index_of(acc->find("bufferView")));
    const Json* vj = item(root_, "bufferViews", index_of(acc->find("bufferView")));
    if (!view || !vj) return out;
    const std::size_t offset = std::size_t(number_of(acc->find("byteOffset"), 0));
    const std::size_t stride = std::max<std::size_t>(std::size_t(number_of(vj->find("byteStride"), 0)), 2 * size);
    if (count > 0 && offset + (count - 1) * stride + 2 * size > view->size()) return out;
    out.resize(count);
    for (std::size_t i = 0; i < count; ++i) {
      const char* e = view->data() + offset + i * stride;
      for (int c = 0; c < 2; ++c) {
        float f = 0.f;
        if (size == 4) {
          std::memcpy(&f, e + 4 * c, 4);
        } else if (size == 2) {
          std::uint16_t v;
          std::memcpy(&v, e + 2 * c, 2);
          f = float(v) / 65535.f;
        } else {
          f = float(std::uint8_t(e[c])) / 255.f;
        }
        out[i][c] = std::isfinite(f) ? f : 0.f;
      }
    }
    return out;
  }

  // The primitive's material: base colour factor and the decoded base colour texture.
  void material(const Json& primitive, SkinnedModel& model) {
    const Json* m = item(root_, "materials", index_of(primitive.find("material")));
    if (!m) return;
    const Json* pbr = m->find("pbrMetallicRoughness");
    if (!pbr) return;
    if (const Json* f = pbr->find("baseColorFactor"); f && f->kind == Json::Kind::array && f->items.size() == 4)
      model.base_color = {float(number_of(&f->items[0], 1)), float(number_of(&f->items[1], 1)),
                          float(number_of(&f->items[2], 1)), float(number_of(&f->items[3], 1))};
    else
      model.base_color = {1.f, 1.f, 1.f, 1.f};
    const Json* bct = pbr->find("baseColorTexture");
    if (!bct) return;
    const Json* tex = item(root_, "textures", index_of(bct->find("index")));
    if (!tex) return;
    const int image = index_of(tex->find("source"));
    if (const Image* img = decoded(image)) model.texture = *img;
  }

 private:
  std::optional<std::string_view> buffer_bytes(int buffer) {
    const Json* b = item(root_, "buffers", buffer);
    if (!b) return std::nullopt;
    auto it = buffers_.find(buffer);
    if (it != buffers_.end()) return std::string_view(it->second);
    const Json* uri = b->find("uri");
    if (!uri) {
      if (buffer == 0 && !bin_.empty()) return bin_;
      return std::nullopt;
    }
    std::string data;
    if (!load_uri(uri->string, data)) return std::nullopt;
    return std::string_view(buffers_.emplace(buffer, std::move(data)).first->second);
  }

  std::optional<std::string_view> view_bytes(int view) {
    const Json* v = item(root_, "bufferViews", view);
    if (!v) return std::nullopt;
    const std::optional<std::string_view> b = buffer_bytes(index_of(v->find("buffer")));
    if (!b) return std::nullopt;
    const double offset = number_of(v->find("byteOffset"), 0), length = number_of(v->find("byteLength"), -1);
    if (offset < 0 || length < 0 || offset + length > double(b->size())) return std::nullopt;
    return b->substr(std::size_t(offset), std::size_t(length));
  }

  bool load_uri(const std::string& uri, std::string& out) {
    if (uri.rfind("data:", 0) == 0) {
      const std::size_t comma = uri.find(',');
      return comma != std::string::npos && uri.find(";base64") < comma &&
             io::decode_base64(std::string_view(uri).substr(comma + 1), out).ok();
    }
    return io::read_file((std::filesystem::path(base_dir_) / uri).string(), std::size_t(1) << 30, out).ok();
  }

  const Image* decoded(int image) {
    if (auto it = images_.find(image); it != images_.end()) return it->second.width ? &it->second : nullptr;
    Image& out = images_[image];
    const Json* ij = item(root_, "images", image);
    if (!ij) return nullptr;
    std::string owned;
    std::optional<std::string_view> bytes;
    if (const Json* uri = ij->find("uri")) {
      if (load_uri(uri->string, owned)) bytes = owned;
    } else {
      bytes = view_bytes(index_of(ij->find("bufferView")));
    }
    if (!bytes) {
      note("image " + std::to_string(image) + " cannot be read; drawn untextured");
      return nullptr;
    }
#if TOONAMP_HAVE_STB_IMAGE
    int w = 0, h = 0, channels = 0;
    stbi_uc* pixels = stbi_load_from_memory(reinterpret_cast<const stbi_uc*>(bytes->data()), int(bytes->size()), &w,
                                            &h, &channels, 4);
    if (!pixels || w <= 0 || h <= 0) {
      if (pixels) stbi_image_free(pixels);
      note("image " + std::to_string(image) + " is not a PNG or JPEG this reader can decode; drawn untextured");
      return nullptr;
    }
    out.width = std::uint32_t(w);
    out.height = std::uint32_t(h);
    out.rgba.assign(pixels, pixels + std::size_t(w) * std::size_t(h) * 4);
    stbi_image_free(pixels);
    return &out;
#else
    note("no image decoder in this build (stb_image); image " + std::to_string(image) + " drawn untextured");
    return nullptr;
#endif
  }

  void note(const std::string& s) {
    if (notes_) notes_->push_back(path_ + ": " + s);
  }

  std::string path_, base_dir_, bytes_;
  std::string_view bin_;
  Json root_;
  std::vector<std::string>* notes_;
  std::map<int, std::string> buffers_;
  std::map<int, Image> images_;
};

}  // namespace

std::vector<SkinnedModel> read_gltf_models(const std::string& path, const io::Gltf& gltf, std::vector<std::string>* notes) {
  Appearance look(path, notes);
  const std::vector<const Json*> prims = look.placed_primitives();
  const bool matched = prims.size() == gltf.meshes.size();
  if (!matched && notes)
    notes->push_back(path + ": " + std::to_string(prims.size()) + " primitives here but " +
                     std::to_string(gltf.meshes.size()) + " meshes read; materials left out");
  std::vector<SkinnedModel> models;
  for (std::size_t i = 0; i < gltf.meshes.size(); ++i) {
    const io::GltfMesh& gm = gltf.meshes[i];
    SkinnedModel m;
    m.name = gm.name;
    m.mesh = gm.mesh;
    m.node = gm.joint;
    if (m.mesh.normals.size() != m.mesh.positions.size()) m.mesh.normals = smooth_normals(m.mesh.positions, m.mesh.indices);
    if (gm.skin >= 0 && std::size_t(gm.skin) < gltf.skins.size() && !m.mesh.joints.empty()) {
      m.binding = gltf.skins[std::size_t(gm.skin)].binding;
    } else {
      // Rigid: every vertex follows the node that carries the mesh.
      m.binding.joints = {std::max(gm.joint, 0)};
      m.binding.inverse_bind = {glm::mat4(1.f)};
      m.mesh.joints.assign(m.mesh.positions.size(), {0, 0, 0, 0});
      m.mesh.weights.assign(m.mesh.positions.size(), glm::vec4(1.f, 0.f, 0.f, 0.f));
    }
    if (matched) {
      m.uvs = look.uvs(*prims[i], m.mesh.positions.size());
      look.material(*prims[i], m);
      if (m.uvs.empty()) m.texture = {};
    }
    models.push_back(std::move(m));
  }
  return models;
}

}  // namespace toonamp::render
