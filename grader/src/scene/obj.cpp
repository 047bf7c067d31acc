// Reading OBJ files (load_obj, parse_obj in mesh.h): the file is read from disk once, and its
// text goes through three parts in turn.
//
// 1. check_obj_text, a pass over the text line by line, is the authority for every error a person
//    fixes at a line: a position needs three finite coordinates between -1e6 and 1e6, a face at
//    most 256 corners, each corner of the form v, v/vt, v//vn or v/vt/vn with indices that refer
//    to what the lines before it define. tinyobjloader would read "nan" as 0, only warn about an
//    index out of range (and may read out of bounds triangulating it), and triangulate a huge
//    polygon in quadratic time.
// 2. read_geometry hands the same text, from memory, to tinyobjloader, which parses the numbers
//    and the faces and triangulates polygons. It opens no file: it reads a stream over the text,
//    and its material reader an empty stream, so an `mtllib` line opens nothing either. What it
//    refuses itself is in lines the pass does not read (`l`, `p`, `vw`), at the line its message
//    names.
// 3. mesh_of builds the Mesh from what tinyobjloader parsed, one vertex per distinct corner.
//
// Why 1 and 2 cannot disagree: both end lines alike ("\n", "\r\n" or a lone "\r"), skip the same
// leading blanks and comment lines and know a line by the same key (v, vt, vn, f), and the pass
// counts what each line defines as tinyobjloader does. It lets through only indices that
// tinyobjloader reads as it does (it is the stricter: "1x" is no index to it, 1 to
// tinyobjloader), so every index it passes is one that tinyobjloader has. The one line they take
// differently is a key with nothing after it: a bare "vt" or "vn", which the pass counts and
// tinyobjloader skips. For a face that refers to one, mesh_of's bounds checks stay as a guard (the
// file without a line, the words as ever), as its check of a finite position does for a number
// the two would read differently.
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <span>
#include <spanstream>
#include <string>
#include <string_view>
#include <system_error>
#include <tuple>
#include <vector>

#include <tiny_obj_loader.h>
#include <glm/glm.hpp>

#include "core/input_file.h"
#include "grader/problem.h"
#include "scene/mesh.h"

namespace grader::scene {
namespace {

// ---- 1. the pass over the text ------------------------------------------------------------

// What the lines so far define, as a face's indices count them.
struct ObjCounts {
  std::size_t positions = 0;
  std::size_t texcoords = 0;
  std::size_t normals = 0;
};

// The line that starts at `pos`, without its end; `pos` moves to the next line. Line ends: "\n",
// "\r\n" or a lone "\r" (as tinyobjloader counts them).
std::string_view next_line(std::string_view text, std::size_t& pos) {
  std::size_t end = pos;
  while (end < text.size() && text[end] != '\n' && text[end] != '\r') ++end;
  const std::string_view line = text.substr(pos, end - pos);
  if (end < text.size() && text[end] == '\r' && end + 1 < text.size() && text[end + 1] == '\n') ++end;
  pos = end + 1;
  return line;
}

std::vector<std::string_view> split_words(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
  return words;
}

// A whole number, with an optional '+'; nothing when `text` is not one.
std::optional<long long> parse_int(std::string_view text) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty()) return std::nullopt;
  long long value = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || ptr != text.data() + text.size()) return std::nullopt;
  return value;
}

enum class NumberKind { ok, not_a_number, not_finite, too_large };

// The largest vertex coordinate an OBJ file may hold: as for the task file's coordinates, far
// enough inside float range that transformed positions and squared distances stay finite.
constexpr double kMaxObjCoordinate = 1e6;

NumberKind parse_coordinate(std::string_view text) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty()) return NumberKind::not_a_number;
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec == std::errc::result_out_of_range) {
    // Too large for a double is not a usable coordinate; too small is just (almost) 0.
    // from_chars leaves value alone here, so tell the two apart by the exponent.
    const std::size_t e = text.find_first_of("eE");
    const std::optional<long long> exponent =
        e != std::string_view::npos ? parse_int(text.substr(e + 1)) : std::nullopt;
    return exponent && *exponent < 0 ? NumberKind::ok : NumberKind::not_finite;
  }
  if (ec != std::errc() || ptr != text.data() + text.size()) return NumberKind::not_a_number;
  if (!std::isfinite(value) || std::abs(value) > std::numeric_limits<float>::max()) {
    return NumberKind::not_finite;
  }
  return std::abs(value) > kMaxObjCoordinate ? NumberKind::too_large : NumberKind::ok;
}

// A `v` line: three coordinates, each a finite number within kMaxObjCoordinate.
Result<void> check_position(const std::vector<std::string_view>& words, const SourceLoc& at) {
  if (words.size() < 4) return fail(at, "a vertex position needs three coordinates");
  for (std::size_t i = 1; i <= 3; ++i) {
    switch (parse_coordinate(words[i])) {
      case NumberKind::ok:
        break;
      case NumberKind::not_a_number:
        return fail(at, "cannot read the vertex coordinate '" + std::string(words[i]) + "'");
      case NumberKind::not_finite:
        return fail(at, "the vertex coordinate '" + std::string(words[i]) +
                            "' is not a finite number (or too large for a float)");
      case NumberKind::too_large:
        return fail(at, "the vertex coordinate '" + std::string(words[i]) +
                            "' is too large: coordinates must be between -1e6 and 1e6 (scale the "
                            "object with the scene's model.scale instead)");
    }
  }
  return {};
}

// One index of a face corner against the count defined so far (OBJ indices are 1-based;
// negative ones count back from the last defined element).
Result<void> check_index(std::string_view text, std::size_t defined, const char* what, const char* plural,
                         std::string_view corner, const SourceLoc& at) {
  const std::optional<long long> index = parse_int(text);
  if (!index) {
    return fail(at, "cannot read the face corner '" + std::string(corner) + "': '" + std::string(text) +
                        "' is not a " + what + " index");
  }
  if (*index == 0) {
    return fail(at, "the face corner '" + std::string(corner) + "' uses " + what +
                        " index 0, but OBJ indices start at 1");
  }
  const long long count = static_cast<long long>(defined);
  const bool valid = *index > 0 ? *index <= count : -*index <= count;
  if (!valid) {
    return fail(at, "the face corner '" + std::string(corner) + "' refers to " + what + " " +
                        std::to_string(*index) + ", but only " + std::to_string(count) + " " +
                        (count == 1 ? std::string(what) + " is" : std::string(plural) + " are") +
                        " defined before this line");
  }
  return {};
}

// One corner of a face: "v", "v/vt", "v//vn" or "v/vt/vn", each index defined before its line.
Result<void> check_corner(std::string_view corner, const ObjCounts& defined, const SourceLoc& at) {
  std::string_view parts[3];
  std::size_t count = 0;
  std::size_t start = 0;
  while (count < 3) {
    const std::size_t slash = corner.find('/', start);
    if (slash == std::string_view::npos) {
      parts[count++] = corner.substr(start);
      break;
    }
    parts[count++] = corner.substr(start, slash - start);
    start = slash + 1;
    if (count == 3)
      return fail(at, "cannot read the face corner '" + std::string(corner) + "'");  // a fourth part
  }
  if (Result<void> ok = check_index(parts[0], defined.positions, "vertex", "vertices", corner, at); !ok)
    return ok;
  if (count >= 2 && !(count == 3 && parts[1].empty())) {
    Result<void> ok =
        check_index(parts[1], defined.texcoords, "texture coordinate", "texture coordinates", corner, at);
    if (!ok) return ok;
  }
  if (count == 3) return check_index(parts[2], defined.normals, "normal", "normals", corner, at);
  return {};
}

// An `f` line: at most kMaxCorners corners, each one check_corner takes.
Result<void> check_face(const std::vector<std::string_view>& words, const ObjCounts& defined,
                        const SourceLoc& at) {
  // tinyobjloader triangulates a polygon in time that grows with the square of its corners
  // (100,000 took 20 s): no mesh needs more than a few per face.
  constexpr std::size_t kMaxCorners = 256;
  if (words.size() - 1 > kMaxCorners) {
    return fail(at, "this face has " + std::to_string(words.size() - 1) +
                        " corners; the grader takes "
                        "faces of at most " +
                        std::to_string(kMaxCorners) + " (split it into triangles)");
  }
  for (std::size_t i = 1; i < words.size(); ++i)
    if (Result<void> ok = check_corner(words[i], defined, at); !ok) return ok;
  return {};
}

// The pass: the first problem, at its line, or nothing.
Result<void> check_obj_text(std::string_view text, const std::string& path) {
  ObjCounts defined;
  SourceLoc at{path, 0, 0};
  for (std::size_t pos = 0; pos < text.size();) {
    const std::string_view line = next_line(text, pos);
    ++at.line;
    const std::vector<std::string_view> words = split_words(line);
    if (words.empty() || words[0].front() == '#') continue;
    const std::string_view key = words[0];
    if (key == "v") {
      if (Result<void> ok = check_position(words, at); !ok) return ok;
      ++defined.positions;
    } else if (key == "vt") {
      ++defined.texcoords;
    } else if (key == "vn") {
      ++defined.normals;  // bad normals are repaired later, not rejected
    } else if (key == "f") {
      if (Result<void> ok = check_face(words, defined, at); !ok) return ok;
    }
  }
  return {};
}

// ---- 2. tinyobjloader -----------------------------------------------------------------------

struct ObjGeometry {
  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
};

// "... line 12 ..." / "line: 12" in a loader message, or 0.
int line_in_message(std::string_view message) {
  std::size_t at = 0;
  while ((at = message.find("line", at)) != std::string_view::npos) {
    std::size_t i = at + 4;
    while (i < message.size() && (message[i] == ' ' || message[i] == ':')) ++i;
    std::size_t digits = i;
    while (digits < message.size() && message[digits] >= '0' && message[digits] <= '9') ++digits;
    if (digits > i && digits - i < 10) {
      int value = 0;
      std::from_chars(message.data() + i, message.data() + digits, value);
      if (value > 0) return value;
    }
    at += 4;
  }
  return 0;
}

std::string trimmed(std::string_view text) {
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) return {};
  const std::size_t last = text.find_last_not_of(" \t\r\n");
  return std::string(text.substr(first, last - first + 1));
}

// The geometry of `text` as tinyobjloader parses it, polygons triangulated; the streams read the
// text where it is (no copy, no file). The arguments are those of its ObjReader::ParseFromString
// with triangulate = true and vertex_color = false, materials read from an empty text.
Result<ObjGeometry> read_geometry(std::string_view text, const std::string& path) {
  std::ispanstream obj(std::span<const char>(text.data(), text.size()));
  std::ispanstream no_mtl(std::span<const char>{});
  tinyobj::MaterialStreamReader materials_reader(no_mtl);
  ObjGeometry geometry;
  std::vector<tinyobj::material_t> materials;
  std::string warning, error;
  if (!tinyobj::LoadObj(&geometry.attrib, &geometry.shapes, &materials, &warning, &error, &obj,
                        &materials_reader, /*triangulate=*/true, /*default_vcols_fallback=*/false)) {
    std::string message = trimmed(error);
    if (message.empty()) message = "the mesh file could not be read";
    return fail(SourceLoc{path, line_in_message(error), 0}, message);
  }
  return geometry;
}

// ---- 3. the mesh --------------------------------------------------------------------------

bool is_finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// The mesh of tinyobjloader's triangles, corner by corner: one vertex per distinct (position,
// normal, texture coordinate) index triple.
class MeshBuilder {
 public:
  MeshBuilder(const tinyobj::attrib_t& attrib, const SourceLoc& file) : attrib_(attrib), file_(file) {}

  // A corner's vertex, added when it is new; a problem when it refers to something that does
  // not exist (the guard of the header's comment) or to a position that is not finite.
  Result<void> add_corner(const tinyobj::index_t& corner) {
    if (corner.vertex_index < 0 ||
        static_cast<std::size_t>(corner.vertex_index) >= attrib_.vertices.size() / 3) {
      return fail(file_, "a face refers to a vertex that does not exist");
    }
    int normal_index = corner.normal_index;
    if (normal_index >= 0 && static_cast<std::size_t>(normal_index) >= attrib_.normals.size() / 3) {
      return fail(file_, "a face refers to a normal that does not exist");
    }
    if (normal_index < 0) normal_index = -1;
    int texcoord_index = corner.texcoord_index;
    if (texcoord_index >= 0 && static_cast<std::size_t>(texcoord_index) >= attrib_.texcoords.size() / 2) {
      return fail(file_, "a face refers to a texture coordinate that does not exist");
    }
    if (texcoord_index < 0) texcoord_index = -1;
    auto [it, inserted] = vertex_of_.try_emplace({corner.vertex_index, normal_index, texcoord_index},
                                                 static_cast<std::uint32_t>(mesh_.positions.size()));
    if (inserted) {
      if (Result<void> added = add_vertex(corner.vertex_index, normal_index, texcoord_index); !added)
        return added;
    }
    mesh_.indices.push_back(it->second);
    return {};
  }

  // The mesh: a problem when it has no triangle that would be drawn. Texture coordinates only
  // where the file has some; normals computed where it has none, repaired where they are bad.
  Result<Mesh> finish() {
    if (mesh_.indices.empty()) return fail(file_, "the mesh file has no triangles");
    bool any_area = false;
    for (std::size_t t = 0; t + 2 < mesh_.indices.size() && !any_area; t += 3)
      any_area = face_normal(mesh_.positions[mesh_.indices[t]], mesh_.positions[mesh_.indices[t + 1]],
                             mesh_.positions[mesh_.indices[t + 2]]) != glm::vec3(0.0f);
    if (!any_area)
      return fail(file_,
                  "every triangle of the mesh file has zero area (its corners are on one line), so "
                  "nothing of it would be drawn");
    if (!any_texcoord_) mesh_.texcoords.clear();
    if (!any_normal_) {
      compute_vertex_normals(mesh_);
    } else {
      // Corners without a normal carry a zero normal here, so they are computed from the faces
      // along with the file's zero-length or non-finite normals.
      repair_normals(mesh_);
    }
    return std::move(mesh_);
  }

 private:
  Result<void> add_vertex(int position_index, int normal_index, int texcoord_index) {
    const std::vector<tinyobj::real_t>& v = attrib_.vertices;
    const std::size_t p = static_cast<std::size_t>(position_index);
    const glm::vec3 position(static_cast<float>(v[3 * p]), static_cast<float>(v[3 * p + 1]),
                             static_cast<float>(v[3 * p + 2]));
    if (!is_finite(position))
      return fail(file_, "a vertex coordinate in the mesh file is not a finite number");
    glm::vec3 normal(0.0f);
    if (normal_index >= 0) {
      const std::size_t q = static_cast<std::size_t>(normal_index);
      normal = glm::vec3(static_cast<float>(attrib_.normals[3 * q]),
                         static_cast<float>(attrib_.normals[3 * q + 1]),
                         static_cast<float>(attrib_.normals[3 * q + 2]));
      any_normal_ = true;
    }
    glm::vec2 texcoord(0.0f);
    if (texcoord_index >= 0) {
      const std::size_t q = static_cast<std::size_t>(texcoord_index);
      texcoord = glm::vec2(static_cast<float>(attrib_.texcoords[2 * q]),
                           static_cast<float>(attrib_.texcoords[2 * q + 1]));
      if (!std::isfinite(texcoord.x) || !std::isfinite(texcoord.y)) texcoord = glm::vec2(0.0f);
      any_texcoord_ = true;
    }
    mesh_.positions.push_back(position);
    mesh_.normals.push_back(normal);
    mesh_.texcoords.push_back(texcoord);
    return {};
  }

  const tinyobj::attrib_t& attrib_;
  SourceLoc file_;
  Mesh mesh_;
  std::map<std::tuple<int, int, int>, std::uint32_t> vertex_of_;
  bool any_normal_ = false, any_texcoord_ = false;
};

// The Mesh of the triangles tinyobjloader made; `file` names the file in problems.
Result<Mesh> mesh_of(const ObjGeometry& geometry, const SourceLoc& file) {
  MeshBuilder builder(geometry.attrib, file);
  for (const tinyobj::shape_t& shape : geometry.shapes) {
    const std::vector<tinyobj::index_t>& idx = shape.mesh.indices;
    std::size_t offset = 0;
    for (const unsigned int corners : shape.mesh.num_face_vertices) {
      const std::size_t fv = corners;
      if (offset + fv > idx.size()) break;
      if (fv == 3) {  // the loader triangulates; anything else is skipped
        for (std::size_t k = 0; k < 3; ++k)
          if (Result<void> added = builder.add_corner(idx[offset + k]); !added)
            return std::unexpected(added.error());
      }
      offset += fv;
    }
  }
  return builder.finish();
}

}  // namespace

Result<Mesh> load_obj(const std::string& path) {
  Result<std::string> read = read_input_file(path, kMaxMeshBytes, "mesh file");
  if (!read) return std::unexpected(read.error());
  return parse_obj(*read, path);
}

Result<Mesh> parse_obj(const std::string& text, const std::string& path) {
  if (Result<void> checked = check_obj_text(text, path); !checked) return std::unexpected(checked.error());
  Result<ObjGeometry> geometry = read_geometry(text, path);
  if (!geometry) return std::unexpected(geometry.error());
  return mesh_of(*geometry, SourceLoc{path, 0, 0});
}

}  // namespace grader::scene
