#include "core/planning/path_csv.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <istream>
#include <map>
#include <string>
#include <ostream>
#include <string_view>
#include <vector>

namespace cdhm::planning {

namespace {

constexpr const char* kColumnNames[] = {"x_m", "y_m", "z_m", "marker"};
constexpr const char* kColumnNamesMm[] = {"x_mm", "y_mm", "z_mm", "marker"};

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r");
  return s.substr(first, last - first + 1);
}

std::vector<std::string_view> splitFields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(trim(line.substr(start, comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return fields;
}

bool equalsIgnoreCase(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

// "file line 5, column 2 (y_m)"; the column part only when column > 0.
std::string where(const std::string& source, int line, int column = 0,
                  const char* const* names = kColumnNames) {
  std::string w = source.empty() ? std::string() : source + " ";
  w += "line " + std::to_string(line);
  if (column > 0) w += ", column " + std::to_string(column) + " (" + names[column - 1] + ")";
  return w;
}

std::string shortest(double v) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, result.ptr);
}

}  // namespace

PathSpec readPathCsv(std::istream& in, const std::string& source) {
  PathSpec spec;
  std::vector<int> waypoint_line;
  std::map<std::string, int> marker_line;
  bool first_data_line = true;
  double scale = 1.0;           // to metres
  std::string unit = "metres";  // of the coordinates, for the messages
  const char* const* names = kColumnNames;
  std::string raw;
  for (int line_no = 1; std::getline(in, raw); ++line_no) {
    const std::string_view line = trim(raw);
    if (line.empty() || line.front() == '#') continue;
    const std::vector<std::string_view> fields = splitFields(line);

    // An optional header before the first waypoint: its names give the unit (metres, or
    // millimetres as the trajectory panel's table shows them).
    if (first_data_line) {
      first_data_line = false;
      if (!fields.empty() && !fields[0].empty() && (fields[0][0] == 'x' || fields[0][0] == 'X')) {
        const auto header_is = [&](std::initializer_list<const char*> names) {
          if (fields.size() != 3 && fields.size() != 4) return false;
          auto name = names.begin();
          for (int c = 0; c < 3; ++c, ++name)
            if (!equalsIgnoreCase(fields[c], *name)) return false;
          return fields.size() == 3 || equalsIgnoreCase(fields[3], "marker");
        };
        if (header_is({"x_m", "y_m", "z_m"}) || header_is({"x", "y", "z"})) {
          scale = 1.0;
        } else if (header_is({"x_mm", "y_mm", "z_mm"})) {
          scale = 1e-3;
          unit = "millimetres";
          names = kColumnNamesMm;
        } else {
          throw PathError(where(source, line_no),
                          "the header must be \"x_m,y_m,z_m\" or \"x,y,z\" (metres) or "
                          "\"x_mm,y_mm,z_mm\" (millimetres), with an optional \",marker\"");
        }
        continue;
      }
    }

    // Three coordinates and an optional marker name.
    if (fields.size() != 3 && fields.size() != 4)
      throw PathError(where(source, line_no),
                      "expected 3 fields (x_m, y_m, z_m) or 4 (with a marker name), got " +
                          std::to_string(fields.size()));
    Eigen::Vector3d p;
    for (int c = 0; c < 3; ++c) {
      const std::string_view f = fields[c];
      double v = 0.0;
      const auto result = std::from_chars(f.data(), f.data() + f.size(), v);
      if (f.empty() || result.ec != std::errc() || result.ptr != f.data() + f.size())
        throw PathError(where(source, line_no, c + 1, names),
                        f.empty() ? "is empty, expected a number in " + unit
                                  : "\"" + std::string(f) + "\" is not a number");
      if (!std::isfinite(v))
        throw PathError(where(source, line_no, c + 1, names),
                        "\"" + std::string(f) + "\" is not a finite number");
      p[c] = v * scale;
    }
    // The same point as the previous line cannot be splined through.
    if (!spec.waypoints_m.empty() && (p - spec.waypoints_m.back()).norm() < 1e-9)
      throw PathError(
          where(source, line_no),
          "same point as line " + std::to_string(waypoint_line.back()) + " (duplicate waypoint)");
    spec.waypoints_m.push_back(p);
    waypoint_line.push_back(line_no);
    if (fields.size() == 4 && !fields[3].empty()) {
      const std::string name(fields[3]);
      // What writePathCsv cannot write back is refused here already (found by fuzzing: a name
      // with a carriage return inside was read, so the path could not be saved again).
      if (name.find_first_of("\"\r\n") != std::string::npos)
        throw PathError(where(source, line_no, 4),
                        "a marker name cannot hold a quote or a line break");
      const auto [it, inserted] = marker_line.emplace(name, line_no);
      if (!inserted)
        throw PathError(where(source, line_no, 4),
                        "marker \"" + name + "\" is already on line " + std::to_string(it->second));
      spec.markers.push_back(MarkerSpec{name, static_cast<int>(spec.waypoints_m.size()) - 1});
    }
  }
  if (spec.waypoints_m.size() < 2)
    throw PathError(
        source.empty() ? std::string("path") : source,
        "a path needs at least 2 waypoints, got " + std::to_string(spec.waypoints_m.size()));
  // Whatever else makes a spec unusable (a waypoint beyond reach, a path too long: found by
  // fuzzing, see findPathSpecProblem), named by the line it is on.
  if (const auto problem = findPathSpecProblem(spec)) {
    using Subject = PathSpecProblem::Subject;
    int line = 0;
    if (problem->subject == Subject::kWaypoint && problem->index >= 0)
      line = waypoint_line[static_cast<std::size_t>(problem->index)];
    if (problem->subject == Subject::kMarker && problem->index >= 0)
      line = marker_line[spec.markers[static_cast<std::size_t>(problem->index)].name];
    throw PathError(line > 0 ? where(source, line) : (source.empty() ? std::string("path") : source),
                    problem->reason);
  }
  return spec;
}

PathSpec readPathCsvFile(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw PathError(file, "cannot be opened for reading");
  return readPathCsv(in, file);
}

void writePathCsv(std::ostream& out, const PathSpec& spec) {
  // One marker name per waypoint, and names CSV can hold.
  std::vector<const std::string*> marker_of(spec.waypoints_m.size(), nullptr);
  for (int m = 0; m < static_cast<int>(spec.markers.size()); ++m) {
    const MarkerSpec& marker = spec.markers[m];
    const std::string where_m = "markers[" + std::to_string(m) + "]";
    if (marker.waypoint < 0 || marker.waypoint >= static_cast<int>(spec.waypoints_m.size()))
      throw PathError(where_m, "is on a waypoint the path does not have");
    if (marker.name.find_first_of(",\"\r\n") != std::string::npos || marker.name.empty() ||
        trim(marker.name) != marker.name)
      throw PathError(where_m, "name \"" + marker.name +
                                   "\" cannot be written to CSV (empty, padded, or with a comma, "
                                   "quote or line break)");
    if (marker_of[marker.waypoint] != nullptr)
      throw PathError(where_m, "CSV holds one marker per waypoint; waypoint " +
                                   std::to_string(marker.waypoint) + " already has \"" +
                                   *marker_of[marker.waypoint] + "\"");
    marker_of[marker.waypoint] = &marker.name;
  }
  out << "# cdhm path: waypoints in m, base frame (x along the feed, y left, z up)\n";
  out << (spec.markers.empty() ? "x_m,y_m,z_m\n" : "x_m,y_m,z_m,marker\n");
  for (std::size_t k = 0; k < spec.waypoints_m.size(); ++k) {
    const Eigen::Vector3d& p = spec.waypoints_m[k];
    out << shortest(p.x()) << ',' << shortest(p.y()) << ',' << shortest(p.z());
    if (!spec.markers.empty()) out << ',' << (marker_of[k] ? *marker_of[k] : std::string());
    out << '\n';
  }
}

void writePathCsvFile(const std::string& file, const PathSpec& spec) {
  std::ofstream out(file);
  if (!out) throw PathError(file, "cannot be opened for writing");
  writePathCsv(out, spec);
  out.flush();
  if (!out) throw PathError(file, "could not be written");
}

}  // namespace cdhm::planning
