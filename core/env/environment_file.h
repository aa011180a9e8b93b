#pragma once
// The environment file (shared/design/environment.md, docs/environments.md): JSON, base frame B,
// metres and degrees. Meshes (STL, OBJ, anything Assimp reads) relative to the file.

#include <string>
#include <string_view>
#include <vector>

#include "core/env/environment.h"

namespace cdhm::io {
class JsonReader;
}

namespace cdhm::env {

/// Reads and checks an environment file. Throws io::InputError naming the file (the mesh file
/// for a mesh that does not load), the field (`solids[2].tube.wall_m`) and the reason: malformed
/// JSON, an unknown shape or key, a size that is not positive, a tube bend tighter than its own
/// bore, directions that are zero or parallel, a mesh that is missing, broken, empty or not finite.
Environment loadEnvironment(const std::string& path);

/// The same from the bytes of a file in memory (the fuzz entry): `name` is what errors name and
/// what mesh files are relative to (meshes are still read from disk).
Environment loadEnvironmentFromBytes(const std::string& name, std::string_view bytes);

/// The array of solids at `key` of `root` in the environment file's solid format (an
/// environment's `solids`, an experiment's `sim.hidden_obstacles`), checked the same way; names
/// unique within the array. Meshes relative to `file`. May be empty.
std::vector<Solid> readSolids(const io::JsonReader& root, const char* key, const std::string& file);

}  // namespace cdhm::env
