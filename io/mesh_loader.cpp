#include "io/mesh_loader.hpp"

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <mutex>
#include <new>
#include <optional>
#include <unordered_map>
#include <unordered_set>

#include "core/error.hpp"
#include "io/assimp_log_capture.hpp"
#include "io/file_frame.hpp"
#include "io/format_precheck.hpp"
#include "io/obj_vertex_scan.hpp"
#include "io/ply_strips.hpp"

namespace sightline::io {
namespace fs = std::filesystem;

double units_to_metres(std::string_view unit) {
  if (unit == "mm") return 0.001;
  if (unit == "cm") return 0.01;
  if (unit == "m") return 1.0;
  if (unit == "in") return 0.0254;
  if (unit == "ft") return 0.3048;
  throw ParameterError("units",
                       "unknown unit '" + std::string(unit) + "' (expected mm, cm, m, in or ft)");
}

namespace {

// One mesh placed in the world by one node.
struct Instance {
  const aiNode* node;
  Eigen::Matrix4d world;
};

Eigen::Matrix4d to_eigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d e;
  e << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3,
      m.d4;
  return e;
}

// Filesystem checks first, so the common mistakes get a precise message instead of whatever
// assimp would say about them.
void check_file(const fs::path& path, std::size_t max_triangles) {
  const std::string file = path.string();
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec && ec != std::errc::no_such_file_or_directory) {
    throw InputError(file, "cannot access the file: " + ec.message());
  }
  if (!fs::exists(st)) throw InputError(file, "no such file");
  if (fs::is_directory(st)) throw InputError(file, "is a directory, not a mesh file");
  if (!fs::is_regular_file(st)) throw InputError(file, "is not a regular file");
  if (::access(path.c_str(), R_OK) != 0) {
    throw InputError(file, "cannot be read (permission denied)");
  }
  std::ifstream probe(path, std::ios::binary);
  if (!probe) throw InputError(file, "cannot be opened for reading");
  const auto size = fs::file_size(path, ec);
  if (!ec && size == 0) throw InputError(file, "the file is empty");
  if (!ec) precheck_format(path, size, max_triangles);
}

// Walks the node hierarchy depth-first, composing transforms. Iterative with a visited set, so
// a corrupt scene with a very deep or cyclic hierarchy cannot overflow the stack or loop.
// `root`, when given, replaces the root node's own transform.
std::vector<Instance> collect_instances(const aiScene& scene,
                                        const std::optional<Eigen::Matrix4d>& root) {
  std::vector<Instance> out;
  if (scene.mRootNode == nullptr) return out;
  std::vector<Instance> stack{
      {scene.mRootNode, root ? *root : to_eigen(scene.mRootNode->mTransformation)}};
  std::unordered_set<const aiNode*> seen;
  while (!stack.empty()) {
    Instance cur = stack.back();
    stack.pop_back();
    if (!seen.insert(cur.node).second) continue;
    if (cur.node->mNumMeshes > 0) out.push_back(cur);
    // Children pushed in reverse so they are visited in file order.
    for (unsigned i = cur.node->mNumChildren; i-- > 0;) {
      const aiNode* child = cur.node->mChildren[i];
      if (child != nullptr) stack.push_back({child, cur.world * to_eigen(child->mTransformation)});
    }
  }
  return out;
}

struct Counts {
  std::size_t triangles = 0;
  std::size_t vertices = 0;
  std::size_t points_lines = 0;
};

// Triangle and vertex totals over all instances, computed before anything big is allocated.
Counts count(const aiScene& scene, const std::vector<Instance>& instances) {
  Counts c;
  for (const auto& inst : instances) {
    for (unsigned k = 0; k < inst.node->mNumMeshes; ++k) {
      const unsigned mi = inst.node->mMeshes[k];
      if (mi >= scene.mNumMeshes || scene.mMeshes[mi] == nullptr) continue;
      const aiMesh& m = *scene.mMeshes[mi];
      std::size_t tris = 0;
      for (unsigned f = 0; f < m.mNumFaces; ++f) {
        if (m.mFaces[f].mNumIndices == 3) {
          ++tris;
        } else if (m.mFaces[f].mNumIndices < 3) {
          ++c.points_lines;
        }
      }
      c.triangles += tris;
      if (tris > 0) c.vertices += m.mNumVertices;
    }
  }
  return c;
}

std::string object_name(const aiNode& node, const aiScene& scene,
                        std::unordered_map<std::string, int>& used) {
  std::string name = node.mName.C_Str();
  if (name.empty() && node.mNumMeshes > 0 && node.mMeshes[0] < scene.mNumMeshes) {
    name = scene.mMeshes[node.mMeshes[0]]->mName.C_Str();
  }
  if (name.empty()) name = "object";
  // Instances usually share a name; suffix repeats so each object stays identifiable.
  const int n = ++used[name];
  return n == 1 ? name : name + "#" + std::to_string(n);
}

// Vertices in the plan frame: rotation * scale * world * p. The rotation is a signed
// permutation (exact), skipped when it is the identity so z-up files keep their every bit.
RawMesh flatten(const aiScene& scene, const std::vector<Instance>& instances, const Counts& c,
                double scale, const Mat3& rotation, const std::string& file) {
  const bool turn = !rotation.isIdentity(0.0);
  RawMesh raw;
  raw.vertices.reserve(c.vertices);
  raw.triangles.reserve(c.triangles);
  raw.object_ids.reserve(c.triangles);
  std::unordered_map<std::string, int> used_names;
  std::size_t source_triangle = 0;  // index in the order the user would count them
  for (const auto& inst : instances) {
    const auto object = static_cast<std::uint32_t>(raw.object_names.size());
    bool has_triangles = false;
    const Eigen::Matrix4d world = inst.world;
    for (unsigned k = 0; k < inst.node->mNumMeshes; ++k) {
      const unsigned mi = inst.node->mMeshes[k];
      if (mi >= scene.mNumMeshes || scene.mMeshes[mi] == nullptr) continue;
      const aiMesh& m = *scene.mMeshes[mi];
      if (m.mVertices == nullptr) continue;
      const std::size_t base = raw.vertices.size();
      bool mesh_used = false;
      for (unsigned f = 0; f < m.mNumFaces; ++f) {
        const aiFace& face = m.mFaces[f];
        if (face.mNumIndices != 3) continue;
        if (!mesh_used) {
          // Copy this instance's vertices once, on its first triangle.
          for (unsigned v = 0; v < m.mNumVertices; ++v) {
            const aiVector3D& p = m.mVertices[v];
            const Eigen::Vector4d w = world * Eigen::Vector4d(p.x, p.y, p.z, 1.0);
            // Projective rows are not expected; divide only when they are there.
            const double h = w.w() == 1.0 || w.w() == 0.0 ? 1.0 : w.w();
            const Vec3 q = Vec3(w.x(), w.y(), w.z()) * (scale / h);
            raw.vertices.push_back(turn ? Vec3(rotation * q) : q);
          }
          mesh_used = true;
        }
        Triangle t;
        for (int j = 0; j < 3; ++j) {
          if (face.mIndices[j] >= m.mNumVertices) {
            throw InputError(file, "triangle " + std::to_string(source_triangle) +
                                       " refers to vertex " + std::to_string(face.mIndices[j]) +
                                       " but its mesh has only " +
                                       std::to_string(m.mNumVertices));
          }
          t[j] = static_cast<std::uint32_t>(base + face.mIndices[j]);
        }
        raw.triangles.push_back(t);
        raw.object_ids.push_back(object);
        has_triangles = true;
        ++source_triangle;
      }
    }
    if (has_triangles) raw.object_names.push_back(object_name(*inst.node, scene, used_names));
  }
  return raw;
}

// Some importers (PLY, found by fuzzing: tests/data/crashers/ply_polygon_flag.ply) flag a mesh
// as having polygons when none of its faces has more than three corners; assimp's Triangulate
// step then fails an assertion and aborts the process. Such a scene is corrupt; refuse it.
void check_primitive_types(const aiScene& scene, const std::string& file) {
  for (unsigned mi = 0; mi < scene.mNumMeshes; ++mi) {
    const aiMesh* m = scene.mMeshes[mi];
    if (m == nullptr || (m->mPrimitiveTypes & aiPrimitiveType_POLYGON) == 0) continue;
    bool has_polygon = false;
    for (unsigned f = 0; f < m->mNumFaces && !has_polygon; ++f) {
      has_polygon = m->mFaces[f].mNumIndices > 3;
    }
    if (!has_polygon) {
      throw InputError(file, "mesh " + std::to_string(mi) +
                                 " is inconsistent (declares polygons but has none); the file "
                                 "is corrupt");
    }
  }
}

// Assimp's logger is global; one import at a time keeps the captured messages per load.
std::mutex& import_mutex() {
  static std::mutex m;
  return m;
}

}  // namespace

LoadedMesh load_mesh(const fs::path& path, const LoadOptions& options) {
  if (options.scale && (!std::isfinite(*options.scale) || !(*options.scale > 0.0))) {
    throw ParameterError("scale",
                         "must be a finite number > 0, got " + std::to_string(*options.scale));
  }
  const auto start = std::chrono::steady_clock::now();
  const std::string file = path.string();
  check_file(path, options.max_triangles);

  LoadedMesh out;
  RawMesh raw;
  // PLY triangle strips are read without assimp, which would keep one triangle of them. PLY
  // states no unit and no up axis: the given ones, else 1 m and +z.
  if (load_ply_strips(path, options.scale.value_or(1.0), options.max_triangles, raw, out.faces)) {
    out.scale = options.scale.value_or(1.0);
    out.scale_source = options.scale ? "given" : "default";
    out.up = options.up.value_or(UpAxis{});
    out.up_source = options.up ? "given" : "default";
    out.to_plan_frame = to_plan_frame(out.up);
    if (!out.to_plan_frame.isIdentity(0.0)) {
      for (auto& v : raw.vertices) v = out.to_plan_frame * v;
    }
  } else {
    out.faces = declared_faces(path);
    std::lock_guard lock(import_mutex());
    AssimpLogCapture log;
    Assimp::Importer importer;
    // Bone-visualisation meshes that some formats (BVH, MD5, SMD) invent are not real surface.
    importer.SetPropertyBool(AI_CONFIG_IMPORT_NO_SKELETON_MESHES, true);
    // Without PreTransformVertices: we flatten the hierarchy ourselves to keep instances apart.
    const unsigned flags =
        aiProcess_Triangulate | aiProcess_SortByPType | aiProcess_ValidateDataStructure;
    const aiScene* scene = nullptr;
    try {
      // Import and post-process in two steps, to check the importer's output in between.
      scene = importer.ReadFile(file, 0);
      if (scene != nullptr) {
        check_primitive_types(*scene, file);
        scene = importer.ApplyPostProcessing(flags);
      }
    } catch (const InputError&) {
      throw;  // ours, already says what is wrong
    } catch (const std::bad_alloc&) {
      throw InputError(file, "out of memory while reading (is the file corrupt?)");
    } catch (const std::exception& e) {
      throw InputError(file, std::string("cannot be read: ") + e.what());
    }
    if (scene == nullptr) {
      std::string why = importer.GetErrorString();
      // Assimp catches allocation failures itself and reports only the exception's name.
      if (why == "std::bad_alloc") why = "out of memory while reading (corrupt element counts?)";
      // Point clouds fail assimp's validation this way; say what it means for us.
      if (why.find("contains no faces") != std::string::npos) {
        why += " (only triangles can be inspected; a point cloud?)";
      }
      throw InputError(file, why.empty() ? "the format is not recognised or the file is malformed"
                                         : why);
    }
    std::string frame_warning;
    const FileFrame frame = file_frame(*scene, options.scale, options.up, frame_warning);
    const std::vector<Instance> instances = collect_instances(*scene, frame.root_transform);
    const Counts counts = count(*scene, instances);
    if (counts.triangles == 0) {
      throw InputError(file, counts.points_lines > 0
                                 ? "no triangles (only " + std::to_string(counts.points_lines) +
                                       " points or lines)"
                                 : "no triangles");
    }
    if (counts.triangles > options.max_triangles) {
      throw InputError(file, "the model has " + std::to_string(counts.triangles) +
                                 " triangles, more than the allowed " +
                                 std::to_string(options.max_triangles) +
                                 "; raise the limit with --max-triangles to load it");
    }
    if (counts.vertices >= std::numeric_limits<std::uint32_t>::max()) {
      throw InputError(file, "too many vertices (" + std::to_string(counts.vertices) +
                                 ") for 32-bit indices");
    }
    out.scale = frame.scale;
    out.scale_source = frame.scale_source;
    out.up = frame.up;
    out.up_source = frame.up_source;
    out.to_plan_frame = frame.to_plan_frame();
    raw = flatten(*scene, instances, counts, out.scale, out.to_plan_frame, file);
    out.points_lines_dropped = counts.points_lines;
    out.warnings = log.messages();
    out.faces.loaded_triangles = counts.triangles;
    count_vertex_use(*scene, out.faces);
    if (!frame_warning.empty()) out.warnings.push_back(frame_warning);
  }
  for (auto& w : face_loss_warnings(out.faces)) out.warnings.push_back(std::move(w));
  if (out.points_lines_dropped > 0) {
    out.warnings.push_back("dropped " + std::to_string(out.points_lines_dropped) +
                           " point and line primitives; only triangles are inspected");
  }
  MeshBuildOptions build;
  build.max_triangles = options.max_triangles;
  try {
    out.mesh = build_mesh(std::move(raw), build);
  } catch (const GeometryError& e) {
    // A bad OBJ vertex is named by the file's line and numbering (the importer renumbers).
    const std::string ext = fs::path(file).extension().string();
    if (ext == ".obj" || ext == ".OBJ") {
      if (auto bad = find_bad_obj_vertex(file, out.scale)) {
        if (e.triangle() != GeometryError::npos)
          *bad += " (triangle " + std::to_string(e.triangle()) + ")";
        throw InputError(file, *bad);
      }
    }
    throw InputError(file, e.what());  // what() keeps "(triangle N)"
  }
  out.load_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace sightline::io
