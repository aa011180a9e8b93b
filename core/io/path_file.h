#pragma once
// A path on its own as JSON (the CSV form is core/planning's, path_csv.h): waypoints in metres in
// the base frame B, markers and end conditions, versioned.
//
//   {"format": "cdhm-path", "version": 1,
//    "waypoints_m": [[2.0, 0, 0], [2.17, 0.02, 0.01], ...],
//    "markers": [{"name": "M1", "waypoint": 1}],        (optional)
//    "start_tangent": [1, 0, 0] | null,                  (optional: default +x; null = natural)
//    "end_tangent": [1, 0, 0] | null}                    (optional: default natural)
// Errors name the file, the dotted field and the reason (io::InputError); unknown keys are refused.

#include <string>

#include "core/io/json_reader.h"
#include "core/planning/path_spec.h"

namespace cdhm::io {

/// Reads and checks a path file (findPathSpecProblem's checks too). Throws InputError.
planning::PathSpec loadPathFile(const std::string& path);
/// The same from text already read (`name` says where in errors).
planning::PathSpec parsePathJson(const std::string& name, const QByteArray& bytes);
/// Writes `spec` as a path file; throws std::runtime_error naming the path if it cannot.
void savePathFile(const std::string& path, const planning::PathSpec& spec);

}  // namespace cdhm::io
