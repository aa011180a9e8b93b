#include "core/env/environment_file.h"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <QDir>
#include <QFileInfo>
#include <cmath>
#include <set>

#include "core/io/json_reader.h"
#include "core/model/tip_camera.h"

namespace cdhm::env {
namespace {

constexpr const char* kFormat = "cdhm-environment";
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
// Sizes beyond this are a unit mistake (millimetres given as metres), not a place an arm goes.
constexpr double kMaxSizeM = 100.0;
constexpr std::size_t kMaxMeshTriangles = 2'000'000;

Eigen::Vector3d vec3(const io::JsonReader& r, const char* key) {
  const std::vector<double> v = r.numbers(key, 3);
  const Eigen::Vector3d out(v[0], v[1], v[2]);
  if (out.cwiseAbs().maxCoeff() > kMaxSizeM) r.fail(key, "is more than 100 m from the base frame's origin");
  return out;
}

Eigen::Vector3d direction(const io::JsonReader& r, const char* key) {
  const std::vector<double> v = r.numbers(key, 3);
  const Eigen::Vector3d out(v[0], v[1], v[2]);
  if (!(out.norm() > 1e-9)) r.fail(key, "must be a direction (not zero)");
  return out.normalized();
}

// A length that must be positive (and below kMaxSizeM).
double length(const io::JsonReader& r, const char* key) {
  const double v = r.number(key);
  if (!(v > 0)) r.fail(key, "must be positive (got " + std::to_string(v) + ")");
  if (v > kMaxSizeM) r.fail(key, "is larger than 100 m (a length in millimetres?)");
  return v;
}

void axis(const io::JsonReader& r, Solid& s) {
  s.from_m = vec3(r, "from_m");
  s.to_m = vec3(r, "to_m");
  if ((s.to_m - s.from_m).norm() < 1e-6) r.fail("to_m", "must differ from from_m (the axis has no length)");
}

void hollowWall(const io::JsonReader& r, Solid& s) {
  s.inner_radius_m = length(r, "inner_radius_m");
  s.wall_m = r.number("wall_m");
  if (!(s.wall_m > 0)) r.fail("wall_m", "the wall must be positive (got " + std::to_string(s.wall_m) + ")");
  if (s.wall_m > kMaxSizeM) r.fail("wall_m", "is larger than 100 m (a length in millimetres?)");
}

void readMesh(const io::JsonReader& r, const std::string& env_file, Solid& s) {
  const std::string name = r.string("file");
  const QString file = QFileInfo(QString::fromStdString(env_file)).absoluteDir().filePath(QString::fromStdString(name));
  s.mesh_file = file.toStdString();
  const double scale = r.number("scale", 1.0);
  if (!(scale > 0)) r.fail("scale", "must be positive");
  s.convex = r.boolean("convex", false);
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rot = Eigen::Matrix3d::Identity();
  if (r.has("pose")) {
    const io::JsonReader p = r.object("pose");
    if (p.has("xyz_m")) xyz = vec3(p, "xyz_m");
    if (p.has("rpy_deg")) {
      const std::vector<double> a = p.numbers("rpy_deg", 3);
      rot = model::rotationFromRpyDeg(a[0], a[1], a[2]);
    }
    p.finish();
  }
  if (!QFileInfo(file).isFile())
    throw io::InputError(s.mesh_file, "", "missing: no such mesh file (" + r.fieldPath("file") + " in " + env_file + ")");
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(s.mesh_file, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                                            aiProcess_PreTransformVertices);
  if (!scene || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE))
    throw io::InputError(s.mesh_file, "", std::string("does not load as a mesh (") + importer.GetErrorString() + ")");
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    const int base = static_cast<int>(s.mesh.vertices.size());
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D& p = mesh->mVertices[v];
      const Eigen::Vector3d q = xyz + rot * (scale * Eigen::Vector3d(p.x, p.y, p.z));
      if (!q.allFinite())
        throw io::InputError(s.mesh_file, "vertex " + std::to_string(v), "is not a finite number");
      s.mesh.vertices.push_back(q);
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines left by the triangulation
      s.mesh.triangles.emplace_back(base + static_cast<int>(face.mIndices[0]), base + static_cast<int>(face.mIndices[1]),
                                    base + static_cast<int>(face.mIndices[2]));
    }
    if (s.mesh.triangles.size() > kMaxMeshTriangles)
      throw io::InputError(s.mesh_file, "", "has more than 2,000,000 triangles");
  }
  if (s.mesh.triangles.empty()) throw io::InputError(s.mesh_file, "", "has no triangles");
}

void readShape(const io::JsonReader& r, const std::string& file, Solid& s) {
  switch (s.shape) {
    case Solid::Shape::kBox: {
      s.center_m = vec3(r, "center_m");
      const std::vector<double> size = r.numbers("size_m", 3);
      for (int k = 0; k < 3; ++k)
        if (!(size[k] > 0) || size[k] > kMaxSizeM)
          r.fail("size_m", "every size must be positive and at most 100 m (size_m[" + std::to_string(k) +
                               "] is " + std::to_string(size[k]) + ")");
      s.size_m = {size[0], size[1], size[2]};
      if (r.has("rpy_deg")) {
        const std::vector<double> a = r.numbers("rpy_deg", 3);
        s.rotation = model::rotationFromRpyDeg(a[0], a[1], a[2]);
      }
      break;
    }
    case Solid::Shape::kSphere:
      s.center_m = vec3(r, "center_m");
      s.radius_m = length(r, "radius_m");
      break;
    case Solid::Shape::kCylinder:
    case Solid::Shape::kCapsule:
      axis(r, s);
      s.radius_m = length(r, "radius_m");
      break;
    case Solid::Shape::kTube:
      axis(r, s);
      hollowWall(r, s);
      break;
    case Solid::Shape::kTubeBend: {
      s.start_m = vec3(r, "start_m");
      s.start_dir = direction(r, "start_dir");
      const Eigen::Vector3d turn = direction(r, "turn_dir");
      const Eigen::Vector3d normal = turn - turn.dot(s.start_dir) * s.start_dir;
      if (normal.norm() < 1e-6) r.fail("turn_dir", "is parallel to start_dir: the bend turns toward no side");
      s.turn_dir = normal.normalized();
      hollowWall(r, s);
      s.bend_radius_m = length(r, "bend_radius_m");
      if (s.bend_radius_m <= s.outerRadius())
        r.fail("bend_radius_m", "must be larger than inner_radius_m + wall_m (" + std::to_string(s.outerRadius()) +
                                    " m): the bend would cut through itself");
      const double deg = r.number("angle_deg");
      if (!(deg > 0 && deg < 360)) r.fail("angle_deg", "must be between 0 and 360 degrees, exclusive");
      s.angle_rad = deg * kDegToRad;
      break;
    }
    case Solid::Shape::kMesh: readMesh(r, file, s); break;
  }
}

}  // namespace

std::vector<Solid> readSolids(const io::JsonReader& root, const char* key, const std::string& file) {
  std::vector<Solid> out;
  const std::vector<io::JsonReader> solids = root.objects(key);
  const QJsonArray raw = root.array(key);
  std::set<std::string> names;
  static constexpr std::pair<const char*, Solid::Shape> kShapes[] = {
      {"box", Solid::Shape::kBox},   {"cylinder", Solid::Shape::kCylinder}, {"sphere", Solid::Shape::kSphere},
      {"capsule", Solid::Shape::kCapsule}, {"tube", Solid::Shape::kTube}, {"tube_bend", Solid::Shape::kTubeBend},
      {"mesh", Solid::Shape::kMesh}};
  for (std::size_t k = 0; k < solids.size(); ++k) {
    const io::JsonReader& r = solids[k];
    Solid s;
    s.name = r.string("name");
    if (s.name.empty()) r.fail("name", "must not be empty");
    if (!names.insert(s.name).second) r.fail("name", "\"" + s.name + "\" names another solid too");
    const char* found = nullptr;
    for (const auto& [shape_key, shape] : kShapes) {
      if (!r.has(shape_key)) continue;
      if (found) r.fail(shape_key, std::string("a solid has one shape; this one has ") + found + " too");
      found = shape_key;
      s.shape = shape;
    }
    if (!found) {
      std::string other;
      for (const QString& k2 : raw[static_cast<qsizetype>(k)].toObject().keys())
        if (k2 != "name") other = k2.toStdString();
      r.fail(other.empty() ? std::string("shape is missing: give one of box, cylinder, sphere, capsule, tube, tube_bend, mesh")
                           : "unknown shape \"" + other + "\" (one of box, cylinder, sphere, capsule, tube, tube_bend, mesh)");
    }
    const io::JsonReader shape = r.object(found);
    readShape(shape, file, s);
    shape.finish();
    r.finish();
    out.push_back(std::move(s));
  }
  return out;
}

namespace {

Environment parse(const std::string& file, const QJsonObject& json) {
  const io::JsonReader root(file, json);
  if (root.string("format") != kFormat) root.fail("format", std::string("must be \"") + kFormat + "\"");
  if (root.integer("version") != 1)
    root.fail("version", "version " + std::to_string(root.integer("version")) + " is not known (this program reads 1)");
  Environment e;
  e.source = file;
  e.name = root.string("name");
  if (root.has("notes")) {
    if (json["notes"].isArray()) root.array("notes");
    else e.notes = root.string("notes");
  }
  e.margin_m = root.number("margin_m", 0.02);
  if (!(e.margin_m >= 0) || e.margin_m > 1.0) root.fail("margin_m", "must be between 0 and 1 m");
  e.solids = readSolids(root, "solids", file);
  if (e.solids.empty()) root.fail("solids", "is empty: an environment has at least one solid");
  root.finish();
  return e;
}

}  // namespace

Environment loadEnvironment(const std::string& path) { return parse(path, io::readJsonObjectFile(path)); }

Environment loadEnvironmentFromBytes(const std::string& name, std::string_view bytes) {
  return parse(name, io::parseJsonObject(name, QByteArray(bytes.data(), static_cast<qsizetype>(bytes.size()))));
}

}  // namespace cdhm::env
